# mite_energy: prices, the per-robot ledger and battery, placement accounting. Pure bookkeeping:
# it depends on sim/ only for the Time type and never sees the event queue.
add_library(mite_energy
  units.cpp
  cost_model.cpp
  usage.cpp
  ledger.cpp
  draw.cpp
  account.cpp
  placement.cpp
  series_csv.cpp
  task_tally.cpp
)
target_link_libraries(mite_energy PUBLIC mite_kernel)
