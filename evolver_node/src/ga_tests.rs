//! Tests of the GA (MODEL.md §9).
