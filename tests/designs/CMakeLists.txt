# GoogleTest suite of condor::designs (tests/designs/*_test.cpp).
