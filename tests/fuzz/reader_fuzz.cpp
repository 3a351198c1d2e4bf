// libFuzzer target: any byte string fed to LabelledLogReader::open_memory and
// read to the end must neither crash, hang nor trip ASan/UBSan.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "drivers/log/labelled_log.hpp"

namespace {
// Written through so that the reads below cannot be optimised away.
volatile std::size_t g_sink = 0;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kinema::log::LabelledLogReader reader;
  reader.set_diagnostic_sink([](const std::string& message) { g_sink = g_sink + message.size(); });
  if (reader.open_memory(std::string(reinterpret_cast<const char*>(data), size), "fuzz")) {
    kinema::log::LogRow row;
    while (reader.next(row)) {
      // Reading every byte of the views lets ASan catch one that outlived its buffer.
      for (std::string_view view : {row.t_text, row.label, row.event}) {
        for (char c : view) g_sink = g_sink + static_cast<unsigned char>(c);
      }
    }
  }
  g_sink = g_sink + reader.summary().size();
  return 0;
}
