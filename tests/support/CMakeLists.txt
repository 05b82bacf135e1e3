add_library(swarmtwin_test_support STATIC process.cpp process.hpp)
add_library(swarmtwin::test_support ALIAS swarmtwin_test_support)
target_include_directories(swarmtwin_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmtwin_test_support PRIVATE swarmtwin::warnings)
