# Qt application tests
