# Bus conformance: the same suite against every built backend, conversions per vendor, and
# Fast DDS <-> Cyclone DDS interoperability (in one process and across processes).
# Each binary uses its own DDS domain id; the tests of one binary share it, so they hold a
# RESOURCE_LOCK and never run concurrently with each other (other tests may run alongside).
add_library(datri_conformance_samples STATIC samples.cc)
datri_target_defaults(datri_conformance_samples)
target_link_libraries(datri_conformance_samples PUBLIC datri_bus)

add_executable(bus_conformance_test bus_conformance_test.cc)
datri_target_defaults(bus_conformance_test)
target_link_libraries(bus_conformance_test PRIVATE datri_conformance_samples GTest::gtest_main)
gtest_discover_tests(bus_conformance_test
  PROPERTIES LABELS conformance RESOURCE_LOCK datri_dds_domain_41 TIMEOUT 60)

add_executable(bus_convert_test convert_test.cc wire_fields_test.cc)
datri_target_defaults(bus_convert_test)
target_link_libraries(bus_convert_test PRIVATE datri_conformance_samples GTest::gtest_main)
if(TARGET datri_bus_fastdds)
  target_compile_definitions(bus_convert_test PRIVATE DATRI_TEST_FASTDDS=1)
endif()
if(TARGET datri_bus_cyclonedds)
  # idlc's C structs: its own parse of datri.idl, the reference for the generated member lists.
  target_compile_definitions(bus_convert_test PRIVATE DATRI_TEST_CYCLONEDDS=1
    DATRI_CYCLONE_C_HEADER="${CMAKE_BINARY_DIR}/idl/cyclonedds/datri.h")
endif()
gtest_discover_tests(bus_convert_test PROPERTIES LABELS conformance)

# The IDL parser of datri-idlgen, on IDL text (no vendor involved).
add_executable(idlgen_parser_test idlgen_parser_test.cc)
datri_target_defaults(idlgen_parser_test)
target_link_libraries(idlgen_parser_test PRIVATE datri_idlgen_lib GTest::gtest_main)
gtest_discover_tests(idlgen_parser_test PROPERTIES LABELS conformance)

if(TARGET datri_bus_fastdds AND TARGET datri_bus_cyclonedds)
  add_executable(datri_conformance_peer conformance_peer.cc)
  datri_target_defaults(datri_conformance_peer)
  target_link_libraries(datri_conformance_peer PRIVATE datri_conformance_samples)

  add_executable(bus_cross_vendor_test cross_vendor_test.cc)
  datri_target_defaults(bus_cross_vendor_test)
  target_link_libraries(bus_cross_vendor_test PRIVATE datri_conformance_samples GTest::gtest_main)
  target_compile_definitions(bus_cross_vendor_test
    PRIVATE DATRI_PEER_EXE="$<TARGET_FILE:datri_conformance_peer>")
  add_dependencies(bus_cross_vendor_test datri_conformance_peer)
  gtest_discover_tests(bus_cross_vendor_test
    PROPERTIES LABELS conformance RESOURCE_LOCK datri_dds_domain_42 TIMEOUT 60)
endif()

# Fast DDS reading FASTRTPS_DEFAULT_PROFILES_FILE: participant and endpoint profiles by name.
if(TARGET datri_bus_fastdds)
  add_executable(fastdds_profiles_test fastdds_profiles_test.cc)
  datri_target_defaults(fastdds_profiles_test)
  target_link_libraries(fastdds_profiles_test
    PRIVATE datri_conformance_samples fastrtps GTest::gtest_main)
  gtest_discover_tests(fastdds_profiles_test
    PROPERTIES LABELS conformance TIMEOUT 60 ENVIRONMENT
    "FASTRTPS_DEFAULT_PROFILES_FILE=${CMAKE_CURRENT_SOURCE_DIR}/fastdds_profiles_test.xml")
endif()

# DDS Security per vendor: certificates from deploy/security/make-certs.sh, each participant a
# datri_security_peer process. One process runs every case (the cases of a vendor share one run
# of the peers), on DDS domains 56 and 57.
if(TARGET datri_bus_fastdds OR TARGET datri_bus_cyclonedds)
  add_executable(datri_security_peer security_peer.cc)
  datri_target_defaults(datri_security_peer)
  target_link_libraries(datri_security_peer PRIVATE datri_bus)

  add_executable(bus_security_test security_test.cc)
  datri_target_defaults(bus_security_test)
  target_link_libraries(bus_security_test PRIVATE datri_bus GTest::gtest_main)
  target_compile_definitions(bus_security_test PRIVATE
    DATRI_SECURITY_PEER="$<TARGET_FILE:datri_security_peer>"
    DATRI_MAKE_CERTS="${PROJECT_SOURCE_DIR}/deploy/security/make-certs.sh")
  if(TARGET datri_bus_fastdds)
    target_compile_definitions(bus_security_test PRIVATE DATRI_TEST_FASTDDS=1)
  endif()
  if(TARGET datri_bus_cyclonedds)
    target_compile_definitions(bus_security_test PRIVATE DATRI_TEST_CYCLONEDDS=1)
  endif()
  add_dependencies(bus_security_test datri_security_peer)
  add_test(NAME bus_security_test COMMAND bus_security_test)
  set_tests_properties(bus_security_test PROPERTIES LABELS "conformance;security" TIMEOUT 180)
endif()
