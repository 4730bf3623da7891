lvstab_add_module(NAME propulsion DEPS lvstab::core lvstab::io)

# The frequency-domain sweeps of R(s) divide complex numbers at every element step and column.
# GCC calls libgcc's __divdc3 for each (a quarter of an exact analysis of the two-propellant
# example); -fcx-fortran-rules expands Smith's formula inline, which is the formula __divdc3
# evaluates for operands in the normal range (it scales only tiny or huge operands, by powers of
# 2, and recovers NaN results): the same quotients, bit for bit, for the sweeps' values
# (tests/propulsion/sweep_division_test.cpp checks detail::sweepQuotient against operator/).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(network.cpp feed_system.cpp TARGET_DIRECTORY lvstab_propulsion
                              PROPERTIES COMPILE_OPTIONS -fcx-fortran-rules)
endif()
