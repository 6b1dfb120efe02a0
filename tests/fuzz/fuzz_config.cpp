// libFuzzer target: experiment config text (what --config reads). Either a validated TrainConfig
// or a ConfigError naming the file, line and field; never a crash.
#include <cstdint>
#include <string>

#include "actor/experiment_config.h"
#include "common/config/config_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1u << 16)) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    copo::learner::TrainConfig c = copo::learner::parse_experiment_text(text, "fuzz.pbtxt");
    // A config that parsed must survive the round trip through its proto form.
    copo::learner::from_proto(copo::learner::to_proto(c));
  } catch (const copo::ConfigError&) {
  }
  return 0;
}
