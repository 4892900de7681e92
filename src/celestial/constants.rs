//! Physical and dynamical parameters (paper, Table "Physical and dynamical parameters").
