# Simbody 3.7 from libsimbody-dev, through its CMake config (its simbody.pc forces C++11).
# Simbody.h does not compile as C++20 (ambiguous operator==): this plugin is built as C++17.
find_package(Simbody CONFIG REQUIRED)
ff_add_plugin(ff-engine-simbody simbody_engine.cpp)
set_target_properties(ff-engine-simbody PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
# GCC 12 reports -Warray-bounds false positives inside Simbody's strided Vec/Row templates once
# they are inlined here (seen with -O2 and the sanitizers); they are Simbody's headers, not this
# plugin, so that one warning is off for this target.
target_compile_options(ff-engine-simbody PRIVATE -Wno-array-bounds)
target_include_directories(ff-engine-simbody SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(ff-engine-simbody PRIVATE SimTKsimbody SimTKmath SimTKcommon)
