# engine/: the core. C++17, no exceptions, no RTTI, no heap in the sample path.
kinema_core_library(engine
  event.cpp
  attitude.cpp
  attitude_filter.cpp
  pipeline.cpp
)
