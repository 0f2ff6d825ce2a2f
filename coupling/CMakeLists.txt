# coupling/: the mill case and, beside the charge and the liner, the run program. One target and
# one namespace per folder; dependencies read top-down:
#   app (tumbler_app, the `tumbler` program)        tumbler::coupling::app
#   signal (tumbler_signal: records, DAQ, compare)  tumbler::coupling::signal
#   io (tumbler_io: HDF5 result, VTK frames)        tumbler::coupling::io
#   exchange (tumbler_exchange: the coupler)        tumbler::coupling::exchange
#   analysis (tumbler_analysis: sensors, signals)   tumbler::coupling::analysis
#   case (tumbler_case: parameters, mill model)     tumbler::coupling::cases ("case" is a keyword)
# Everything here builds in the lean configuration too (no deal.II, VTK or MPI: serial HDF5),
# without the deal.II model's parts: the liner's mirror for frames and statics (exchange), the
# frames (io) and the `mesh` and `liner` commands (app).
# A lean build on a host without HDF5's headers still builds the charge, the liner and their
# benchmarks: it leaves out the result file and the program.
find_package(fmt REQUIRED)  # here, so that every folder below sees its target
add_subdirectory(case)
add_subdirectory(analysis)
add_subdirectory(exchange)
if(TUMBLER_LEAN)
  find_package(HDF5 COMPONENTS C)
  if(NOT HDF5_FOUND)
    message(STATUS "Tumbler: no HDF5; the lean build leaves out the result file and the program")
    return()
  endif()
endif()
add_subdirectory(io)
add_subdirectory(signal)
add_subdirectory(app)
