//! Physics tests of gravkernel (filled in below).
