# The MCAP file format (the public MCAP specification, major version 0): a writer with zstd
# chunks, indexes and a summary, and a bounded reader that also recovers cut files. No DDS, no
# JSON: what the bytes of a message mean is the caller's business. libzstd and zlib (CRC-32).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
add_library(swarmtwin_mcap mcap.hpp bytes.cpp bytes.hpp writer.cpp writer.hpp reader.cpp reader.hpp)
add_library(swarmtwin::mcap ALIAS swarmtwin_mcap)
target_link_libraries(swarmtwin_mcap
  PUBLIC swarmtwin::common
  PRIVATE PkgConfig::ZSTD ZLIB::ZLIB swarmtwin::warnings)
