// The owner of the precompiled header that every GoogleTest executable reuses (tests/CMakeLists.txt:
// buffy_test_pch). It has no code of its own: it exists so that the header is compiled once, with
// exactly the flags the test executables have (-fPIE, GTest's definitions, the sanitizers).
