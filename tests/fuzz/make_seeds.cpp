// Writes the seed corpus of the fuzz targets (tests/fuzz/corpus, committed): well-formed inputs
// that reach deep into the code, which the fuzzer then mutates.
//   copo_fuzz_seeds DIR   ->  DIR/fragment/*.cdr, DIR/checkpoint/*.bin
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "actor/wire_format.h"
#include "idl/copoPubSubTypes.h"
#include "learner/checkpoint.h"
#include "learner/local_trainer.h"

namespace {

void write(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  std::printf("%s (%zu bytes)\n", p.c_str(), bytes.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: copo_fuzz_seeds DIR\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path dir = argv[1];
  fs::create_directories(dir / "fragment");
  fs::create_directories(dir / "checkpoint");
  copo::learner::TrainConfig c;  // the fuzz_checkpoint trainer's config
  c.scene.scene = "roundabout";
  c.scene.num_agents = 4;
  c.scene = copo::sim::resolve_scene_config(c.scene);
  c.env_steps_per_batch = 20;
  c.hidden = 8;
  copo::learner::LocalTrainer trainer(c);
  copo::wire::TrajectoryFragmentPubSubType type;
  for (int k = 0; k < 3; ++k) {
    copo::learner::Batch b;
    trainer.collector().collect(trainer.policy(), trainer.lcf(), b);
    // Accepted by fuzz_fragment's gate: run "", digest 0, version 5, sequence k.
    copo::wire::TrajectoryFragment f =
        copo::learner::to_fragment(b, {"", 1, static_cast<uint64_t>(k), 5, "roundabout", 0, 42});
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&f)());
    if (!type.serialize(&f, &payload)) return 1;
    write(dir / "fragment" / ("valid_" + std::to_string(k) + ".cdr"),
          std::string(reinterpret_cast<const char*>(payload.data), payload.length));
  }
  const std::string tmp = (dir / "checkpoint" / "checkpoint.bin").string();
  copo::learner::write_checkpoint_file(tmp, trainer.checkpoint());
  std::string payload;
  trainer.checkpoint().SerializeToString(&payload);
  write(dir / "checkpoint" / "payload.bin", payload);
  std::printf("%s\n", tmp.c_str());
  return 0;
}
