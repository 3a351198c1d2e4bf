// kinema firmware — the engine's storage, a static buffer of exactly
// sizeof(kinema_engine) (C cannot see that size at compile time; C++ can).
#include <cstddef>

#include "apps/embedded/kinema_engine.hpp"

extern "C" {
alignas(KINEMA_STORAGE_ALIGN) unsigned char kinema_fw_storage[sizeof(kinema_engine)];
extern const size_t kinema_fw_storage_size;
const size_t kinema_fw_storage_size = sizeof(kinema_engine);
}
