# datri-triangulate: offline JSON front end of the estimator core.
add_library(datri_triangulate_io triangulate_io.cc)
datri_target_defaults(datri_triangulate_io)
target_link_libraries(datri_triangulate_io PUBLIC datri_estimator_core nlohmann_json::nlohmann_json)

add_executable(datri-triangulate main.cc)
datri_target_defaults(datri-triangulate)
target_link_libraries(datri-triangulate PRIVATE datri_triangulate_io CLI11::CLI11)
