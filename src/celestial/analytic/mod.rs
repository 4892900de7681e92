//! The analytical theory of Sect. 3: Cassini state and free librations.
