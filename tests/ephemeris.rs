//! TASS1.7, compact and circular ephemerides, and the fast stepper.
