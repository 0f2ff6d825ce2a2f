# deal.II 9.4 as one interface target, tumbler_deal_ii, for every part that uses it.
# deal_ii_setup_target() uses the plain target_link_libraries signature, which clashes with the
# keyword signature used here; so its include directories and release libraries are taken directly.
include_guard(GLOBAL)
find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II)
add_library(tumbler_deal_ii INTERFACE)
target_include_directories(tumbler_deal_ii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(tumbler_deal_ii INTERFACE ${DEAL_II_LIBRARIES_RELEASE})
