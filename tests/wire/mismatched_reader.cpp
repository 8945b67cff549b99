// A client whose GraspResult type graspd cannot match (result_with_skipped.idl): it reads
// graspd/v1/grasp_result until SIGTERM and prints how many of graspd's writers it found
// incompatible. test_published_wire checks that graspd logs it.
//   test_wire_mismatched_reader DOMAIN CYCLONE_XML
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <dds/dds.h>

#include "result_with_skipped.h"

namespace {
volatile std::sig_atomic_t stop = 0;
void on_signal(int) { stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DOMAIN CYCLONE_XML\n", argv[0]);
    return 2;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  const auto domain = static_cast<dds_domainid_t>(std::atoi(argv[1]));
  std::ifstream in(argv[2]);
  std::stringstream xml;
  xml << in.rdbuf();
  const dds_entity_t d = dds_create_domain(domain, xml.str().c_str());
  const dds_entity_t p = dds_create_participant(domain, nullptr, nullptr);
  const dds_entity_t t = dds_create_topic(p, &graspd_v1_GraspResult_desc, "graspd/v1/grasp_result", nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t r = dds_create_reader(p, t, qos, nullptr);
  dds_delete_qos(qos);
  if (d < 0 || p < 0 || t < 0 || r < 0) {
    std::fprintf(stderr, "could not create the reader\n");
    return 1;
  }
  uint32_t reported = 0;
  while (!stop) {
    dds_requested_incompatible_qos_status_t s{};
    dds_get_requested_incompatible_qos_status(r, &s);
    if (s.total_count != reported) {
      reported = s.total_count;
      std::printf("incompatible writers: %u (policy %u)\n", s.total_count, s.last_policy_id);
      std::fflush(stdout);
    }
    dds_sleepfor(DDS_MSECS(50));
  }
  dds_delete(d);
  return 0;
}
