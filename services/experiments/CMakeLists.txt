# The experiment campaign runner (paper §6): in-process missions on a thread pool, Fig. 6 metrics,
# CSV / JSON / SVG reports. No DDS: the optional DDS check runs swarmtwin-sim as a child process.
add_library(swarmtwin_experiments
  box_plot_svg.cpp box_plot_svg.hpp
  campaign.cpp campaign.hpp
  dds_check.cpp dds_check.hpp
  report.cpp report.hpp
  scenario_generator.cpp scenario_generator.hpp
  statistics.cpp statistics.hpp
  trial_metrics.cpp trial_metrics.hpp)
add_library(swarmtwin::experiments ALIAS swarmtwin_experiments)
target_link_libraries(swarmtwin_experiments
  PUBLIC swarmtwin::scenario swarmtwin::simcore swarmtwin::sim_result swarmtwin::common nlohmann_json::nlohmann_json
  PRIVATE swarmtwin::warnings Threads::Threads)

add_executable(swarmtwin_campaign campaign_main.cpp)
set_target_properties(swarmtwin_campaign PROPERTIES OUTPUT_NAME swarmtwin-campaign)
target_link_libraries(swarmtwin_campaign PRIVATE swarmtwin::experiments CLI11::CLI11 swarmtwin::warnings)
