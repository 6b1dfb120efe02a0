#pragma once
// The DDS flags that copo_learner, copo_actor and the benchmarks share.
#include <CLI/CLI.hpp>
#include <string>

#include "common/dds/dds_node.h"

namespace copo::dds {

struct DdsFlags {
  DdsOptions options;
  std::string transport = "shm,udp";
};

inline void add_dds_flags(CLI::App& app, DdsFlags& f) {
  app.add_option("--domain", f.options.domain, "DDS domain (0..101)")->check(CLI::Range(0, 101));
  app.add_option("--transport", f.transport,
                 "shm,udp (default) | udp | shm: udp alone for processes on other hosts or in "
                 "other network namespaces");
  app.add_option("--discovery-server", f.options.discovery_server,
                 "IP:PORT of a Fast DDS discovery server (deploy/discovery.sh); no multicast");
  app.add_option("--peers", f.options.peers,
                 "static discovery peers, IP or IP:PORT (comma separated); no multicast")
      ->delimiter(',');
  app.add_option("--interface", f.options.interface_address,
                 "IPv4 address of the one interface UDP binds to and announces, or 'any'; "
                 "default: 127.0.0.1 (closed to the network) unless --discovery-server or "
                 "--peers is given, then any");
  app.add_option("--dds-profile", f.options.profile_file,
                 "participant QoS from this XML profile (deploy/dds/copo_profiles.xml)");
  app.add_option("--secure", f.options.secure_dir,
                 "DDS Security: the directory deploy/security/make_certs.sh wrote (the same on "
                 "every host); authenticated, access-controlled and encrypted");
}

// Applies --transport; throws DdsError naming the flag when it is not one of the choices.
// `role` picks the identity and permissions under --secure.
inline DdsOptions resolve_dds_flags(const DdsFlags& f, const std::string& role) {
  DdsOptions o = f.options;
  o.secure_role = role;
  if (f.transport == "shm,udp" || f.transport == "udp,shm") {
    o.shared_memory = o.udp = true;
  } else if (f.transport == "udp") {
    o.shared_memory = false;
    o.udp = true;
  } else if (f.transport == "shm") {
    o.shared_memory = true;
    o.udp = false;
  } else {
    throw DdsError("--transport: '" + f.transport + "' is not shm,udp | udp | shm");
  }
  if (!o.discovery_server.empty() && !o.udp)
    throw DdsError("--discovery-server needs the udp transport");
  return o;
}

}  // namespace copo::dds
