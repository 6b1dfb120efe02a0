// For the fault tests: once every process of a test has ended, removes what they left in
// /dev/shm (dead segments, and the ports of the test's domain only), so that the tests leave
// /dev/shm as they found it. Prints what it removed as one JSON line.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "common/dds/shm_space.h"

int main(int argc, char** argv) {
  CLI::App app{"copo_shm_clean: remove the Fast DDS files of dead processes of one domain"};
  int domain = 0;
  std::string dir = "/dev/shm";
  double min_age = 0;
  app.add_option("--domain", domain, "DDS domain whose dead ports are removed")
      ->required()
      ->check(CLI::Range(0, 232));
  app.add_option("--dir", dir, "the shared-memory directory");
  app.add_option("--min-age", min_age, "leave files younger than this (seconds)");
  CLI11_PARSE(app, argc, argv);
  const copo::dds::ShmCleanup c = copo::dds::remove_dead_shm_files(dir, min_age, true, domain);
  std::printf("{\"segments\": %d, \"ports\": %d, \"bytes\": %llu}\n", c.segments, c.ports,
              static_cast<unsigned long long>(c.bytes));
  return 0;
}
