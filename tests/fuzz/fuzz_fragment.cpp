// libFuzzer target: a DDS sample's bytes as the learner receives them. CDR-deserialised into a
// TrajectoryFragment (Fast CDR must refuse, not crash), then through the learner's gate and the
// wire conversion: every input is either refused with a reason or becomes a consistent batch.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>

#include "actor/wire_format.h"
#include "idl/copoPubSubTypes.h"
#include "learner/fragment_gate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1u << 22)) return 0;
  static copo::wire::TrajectoryFragmentPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  copo::wire::TrajectoryFragment f;
  try {
    if (!type.deserialize(&payload, &f)) return 0;
  } catch (const std::exception&) {
    return 0;  // Fast CDR throws NotEnoughMemoryException on truncated input
  }
  // The gate as a learner of run "" with config digest 0 and Roundabout observations sees it.
  copo::learner::GateSettings s;
  s.obs_dim = 91;
  s.max_transitions = 20000;
  static copo::learner::FragmentGate gate(s);
  copo::learner::Batch b;
  const std::string reason = gate.check(f, 5, {}, &b);
  if (reason.empty()) {
    // Accepted: the batch must be consistent and finite.
    if (b.obs.rows() != 91 || !b.obs.allFinite()) __builtin_trap();
  }
  // And the conversion alone, without the gate's earlier checks.
  try {
    copo::learner::from_fragment(f);
  } catch (const copo::learner::WireError&) {
  }
  return 0;
}
