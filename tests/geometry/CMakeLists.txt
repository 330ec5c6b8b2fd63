# GoogleTest suite of condor::geometry (tests/geometry/*_test.cpp).
