include(GoogleTest)
# Each test folder mirrors a module; a folder joins the suite once it has a CMakeLists.txt.
foreach(dir IN ITEMS unit/agents unit/target unit/channel unit/estimator unit/world unit/env unit/trainer unit/plot
                     conformance integration e2e)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
