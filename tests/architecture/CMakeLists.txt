# The layer rule of src/README.md on the source itself (every #include, every linked target),
# with planted violations showing that each kind is caught.
crawlbench_test(layer_test SOURCES layer_test.cpp)
