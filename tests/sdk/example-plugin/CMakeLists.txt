# A fingerforge plugin built out of tree, against the installed SDK only: the example of
# docs/plugins.md ("Building a plugin out of tree") and the project that tests/sdk/out_of_tree.sh
# configures against a `cmake --install`ed fingerforge.
cmake_minimum_required(VERSION 3.16)
project(fingerforge-example-groove LANGUAGES CXX)

find_package(fingerforge 0.1 REQUIRED)

fingerforge_add_plugin(example-groove groove_fingers.cpp)
target_compile_features(example-groove PRIVATE cxx_std_17)
install(TARGETS example-groove LIBRARY DESTINATION ${FINGERFORGE_PLUGIN_DIR})
