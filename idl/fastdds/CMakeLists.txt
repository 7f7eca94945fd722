# Fast DDS backend. Type support is generated from idl/datri.idl by fastddsgen into the build tree
# (${CMAKE_CURRENT_BINARY_DIR}/gen, included as "idl/fastdds/gen/...").
if(NOT DATRI_WITH_FASTDDS)
  return()
endif()
find_program(DATRI_FASTDDSGEN fastddsgen REQUIRED)

set(gen_dir ${CMAKE_BINARY_DIR}/idl/fastdds/gen)
set(gen_files ${gen_dir}/datri.h ${gen_dir}/datri.cxx ${gen_dir}/datriPubSubTypes.h
              ${gen_dir}/datriPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  # -cs: case-sensitive (member `header` next to type `Header`).
  COMMAND ${DATRI_FASTDDSGEN} -cs -replace -d ${gen_dir} ${DATRI_IDL_FILE}
  DEPENDS ${DATRI_IDL_FILE}
  COMMENT "fastddsgen datri.idl"
  VERBATIM)
# Generated code is not ours: no -Werror on it.
set_source_files_properties(${gen_dir}/datri.cxx ${gen_dir}/datriPubSubTypes.cxx
                            PROPERTIES COMPILE_OPTIONS "-w")

add_library(datri_bus_fastdds STATIC fastdds_bus.cc convert.cc ${gen_files})
datri_target_defaults(datri_bus_fastdds)
target_include_directories(datri_bus_fastdds SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}>)
target_link_libraries(datri_bus_fastdds PUBLIC datri_bus_api fastrtps fastcdr)
