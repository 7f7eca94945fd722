# datri_channel_core: the three-stage delay pipeline (staleness, latency, dropout), AoI and the
# dual-path (clean/noisy) streams. Plain C++, no DDS.
add_library(datri_channel_core config.cc models.cc)
datri_target_defaults(datri_channel_core)
target_link_libraries(datri_channel_core PUBLIC datri_base yaml-cpp)
