add_library(datri_bus_inproc STATIC inproc_bus.cc)
datri_target_defaults(datri_bus_inproc)
target_link_libraries(datri_bus_inproc PUBLIC datri_bus_api PRIVATE Threads::Threads)
