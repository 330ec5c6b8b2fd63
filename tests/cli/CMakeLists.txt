# GoogleTest suite of condor::cli (tests/cli/*_test.cpp).
