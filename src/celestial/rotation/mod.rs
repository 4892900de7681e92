//! Hamilton's equations of the rotation in the modified Andoyer variables (Sect. 2, 4.1).
