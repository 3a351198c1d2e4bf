# engine/: the core. C++17, no exceptions, no RTTI, no heap in the sample path.
kinema_core_library(engine
  event.cpp
  attitude.cpp
  attitude_filter.cpp
  pipeline.cpp
)
target_compile_definitions(engine PUBLIC
  KINEMA_WITH_MAG=$<BOOL:${KINEMA_WITH_MAG}>
  KINEMA_WITH_ATTITUDE=$<BOOL:${KINEMA_WITH_ATTITUDE}>
  KINEMA_EVENT_QUEUE_CAPACITY=${KINEMA_EVENT_QUEUE_CAPACITY})
