# What a run measures: lifter sensors and their angle-binned signals, signature features, wear
# maps and totals, power, the energy ledger, the charge's and the pulp's field averages and where
# the pulp is, the containment check.
add_library(tumbler_analysis STATIC
  src/angle_binned_signal.cc
  src/charge_containment.cc
  src/charge_field_average.cc
  src/energy_ledger.cc
  src/lifter_sensors.cc
  src/liner_wear_map.cc
  src/power_record.cc
  src/shell_sensors.cc
  src/signature_features.cc
  src/slurry_distribution.cc
  src/wear_totals.cc)
target_include_directories(tumbler_analysis PUBLIC include)
target_link_libraries(tumbler_analysis PUBLIC tumbler_case tumbler_structure_explicit
                      fmt::fmt)
