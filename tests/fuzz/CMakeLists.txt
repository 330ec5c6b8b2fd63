# libFuzzer targets (CONDOR_FUZZ=ON, clang): mesh loading + checking, design-file parsing.
