# Integration tests: real processes over DDS (see below).
