# Cyclone DDS backend. C type support is generated from idl/datri.idl by idlc (idlc_generate from
# find_package(CycloneDDS)) into ${CMAKE_CURRENT_BINARY_DIR}, included as "idl/cyclonedds/datri.h".
if(NOT DATRI_WITH_CYCLONEDDS)
  return()
endif()

idlc_generate(TARGET datri_idl_cyclonedds FILES ${DATRI_IDL_FILE})
# Generated code is not ours: no -Werror on it.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/datri.c PROPERTIES COMPILE_OPTIONS "-w")

add_library(datri_bus_cyclonedds STATIC cyclonedds_bus.cc convert.cc)
datri_target_defaults(datri_bus_cyclonedds)
target_include_directories(datri_bus_cyclonedds SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}>)
target_link_libraries(datri_bus_cyclonedds PUBLIC datri_bus_api CycloneDDS::ddsc
                      PRIVATE datri_idl_cyclonedds)
