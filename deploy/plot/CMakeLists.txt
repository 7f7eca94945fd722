# datri_plot: one function per figure kind (figures.h), drawn by gnuplot at run time (an optional
# dependency, not linked); datri-plot: the command line over it.
add_library(datri_plot csv_table.cc gnuplot.cc panels.cc trace_data.cc curves_figure.cc
                       series_figures.cc trace_figure.cc table_figure.cc report_figures.cc)
datri_target_defaults(datri_plot)
target_link_libraries(datri_plot PUBLIC datri_estimator_core datri_channel_core datri_target_core
                                        nlohmann_json::nlohmann_json)

add_executable(datri-plot plot_main.cc)
datri_target_defaults(datri-plot)
target_link_libraries(datri-plot PRIVATE datri_plot CLI11::CLI11)
