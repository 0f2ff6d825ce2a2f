# Sensor signals: the sensor model (a DAQ's units, anti-alias filter, sampling, noise, ADC and
# trigger), the documented record format (CSV), the sensors of a result file, and the comparison
# of two records (passages, features with their spread, alignment, calibration, shape).
add_library(tumbler_signal STATIC
  src/daq_chain.cc
  src/lifter_passages.cc
  src/result_sensors.cc
  src/signal_compare.cc
  src/signal_record.cc
  src/signal_units.cc)
target_include_directories(tumbler_signal PUBLIC include)
target_link_libraries(tumbler_signal PUBLIC tumbler_io tumbler_analysis)
