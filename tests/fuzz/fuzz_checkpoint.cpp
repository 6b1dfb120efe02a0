// libFuzzer target: checkpoint bytes. The framing (magic, version, length, checksum) refuses
// corrupt files; a payload that passes it (a well-formed but hostile Checkpoint, e.g. written by
// another build or edited) must be refused by the trainer's restore with a CheckpointError or
// ConfigError, never crash it. The input is tried both as a whole file and as a payload.
#include <cstdint>
#include <string>

#include "common/config/config_error.h"
#include "learner/checkpoint.h"
#include "learner/copo_trainer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1u << 20)) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    copo::learner::parse_checkpoint_bytes(bytes, "fuzz.bin");
  } catch (const copo::learner::CheckpointError&) {
  }
  copo::proto::Checkpoint ckpt;
  if (!ckpt.ParseFromString(bytes)) return 0;
  static copo::learner::CopoTrainer* trainer = [] {
    copo::learner::TrainConfig c;
    c.scene.scene = "roundabout";
    c.scene.num_agents = 4;
    c.scene = copo::sim::resolve_scene_config(c.scene);
    c.env_steps_per_batch = 20;
    c.hidden = 8;
    return new copo::learner::CopoTrainer(c);
  }();
  try {
    trainer->restore(ckpt);
  } catch (const copo::learner::CheckpointError&) {
  } catch (const copo::ConfigError&) {
  }
  return 0;
}
