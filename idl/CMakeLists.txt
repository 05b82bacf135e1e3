# The one wire contract. Generated code lives only in the build tree.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(_idl_names common robot twin query)
set(_idl_files)
set(_gen_files)
set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds/idl)
foreach(_name IN LISTS _idl_names)
  list(APPEND _idl_files ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.idl)
  foreach(_suffix .h .cxx PubSubTypes.h PubSubTypes.cxx)
    list(APPEND _gen_files ${_gen_dir}/${_name}${_suffix})
  endforeach()
endforeach()

# One command for all files: fastddsgen 2.3 also rewrites the outputs of #included IDL files, so
# one command per file would race under -j and miss include dependencies.
add_custom_command(
  OUTPUT ${_gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${_gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${_idl_files} > fastddsgen.log
  DEPENDS ${_idl_files}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "fastddsgen: generating C++ types from idl/*.idl"
  VERBATIM)

add_library(swarmtwin_idl ${_gen_files})
add_library(swarmtwin::idl ALIAS swarmtwin_idl)
# Generated headers include each other as "robot.h"; clients include "idl/robot.h".
target_include_directories(swarmtwin_idl SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/fastdds ${_gen_dir})
target_link_libraries(swarmtwin_idl PUBLIC fastrtps fastcdr)
set_target_properties(swarmtwin_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The same IDL as Cyclone DDS C types (idlc), for the interop client and tests.
if(SWARMTWIN_BUILD_INTEROP)
  find_package(CycloneDDS REQUIRED)
  find_program(IDLC idlc REQUIRED)
  set(_c_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone/idl)
  set(_c_files)
  foreach(_name IN LISTS _idl_names)
    add_custom_command(
      OUTPUT ${_c_dir}/${_name}.c ${_c_dir}/${_name}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_c_dir}
      COMMAND ${IDLC} -I ${CMAKE_CURRENT_SOURCE_DIR} -o ${_c_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.idl
      DEPENDS ${_idl_files}
      COMMENT "idlc: generating C types from idl/${_name}.idl"
      VERBATIM)
    list(APPEND _c_files ${_c_dir}/${_name}.c ${_c_dir}/${_name}.h)
  endforeach()
  add_library(swarmtwin_idl_c STATIC ${_c_files})
  add_library(swarmtwin::idl_c ALIAS swarmtwin_idl_c)
  target_include_directories(swarmtwin_idl_c SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/cyclone ${_c_dir})
  target_link_libraries(swarmtwin_idl_c PUBLIC CycloneDDS::ddsc)
endif()
