/* security-probe: one DDS participant with one reader or writer on a topic, for checking what
 * the DDS Security profile allows (deploy/secure/check.sh).
 *
 *   security-probe pub|sub TOPIC SECONDS
 *
 * Domain: $PROBE_DOMAIN (default 0). Cyclone configures itself from CYCLONEDDS_URI. Prints one
 * line per step and, at the end, "matched N" and "wrote N" or "received N".
 * Exit status: 0 when every entity was created (whether or not anything matched), 3 when one
 * was refused by DDS Security, 1 on any other failure, 2 on bad arguments. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "probe_msg.h"

static int created(const char *what, dds_entity_t e) {
  printf("%s: %s\n", what, e < 0 ? dds_strretcode(e) : "ok");
  fflush(stdout);
  if (e >= 0) return 0;
  return e == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY ? 3 : 1;
}

int main(int argc, char **argv) {
  if (argc != 4 || (strcmp(argv[1], "pub") != 0 && strcmp(argv[1], "sub") != 0)) {
    fprintf(stderr, "usage: security-probe pub|sub TOPIC SECONDS\n");
    return 2;
  }
  const int pub = strcmp(argv[1], "pub") == 0;
  const dds_duration_t run_for = (dds_duration_t)(atof(argv[3]) * 1e9);
  const char *domain_env = getenv("PROBE_DOMAIN");
  const dds_domainid_t domain = domain_env ? (dds_domainid_t)atoi(domain_env) : 0;
  const dds_time_t start = dds_time();
  int rc;

  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if ((rc = created("participant", participant)) != 0) return rc;
  dds_entity_t topic = dds_create_topic(participant, &ProbeMsg_desc, argv[2], NULL, NULL);
  if ((rc = created("topic", topic)) != 0) return rc;
  dds_qos_t *qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t endpoint = pub ? dds_create_writer(participant, topic, qos, NULL)
                              : dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if ((rc = created(pub ? "writer" : "reader", endpoint)) != 0) return rc;

  uint32_t matched = 0;
  int count = 0;
  while (dds_time() - start < run_for) {
    uint32_t now_matched;
    if (pub) {
      dds_publication_matched_status_t st;
      dds_get_publication_matched_status(endpoint, &st);
      now_matched = st.current_count;
    } else {
      dds_subscription_matched_status_t st;
      dds_get_subscription_matched_status(endpoint, &st);
      now_matched = st.current_count;
    }
    if (now_matched > matched) {
      printf("matched %u after %.2f s\n", now_matched, (double)(dds_time() - start) / 1e9);
      fflush(stdout);
      matched = now_matched;
    }
    if (pub) {
      ProbeMsg m = {count++, "GRASPD-PROBE-PLAINTEXT"};
      dds_write(endpoint, &m);
      dds_sleepfor(DDS_MSECS(100));
    } else {
      void *samples[16] = {NULL};
      dds_sample_info_t infos[16];
      const int n = dds_take(endpoint, samples, infos, 16, 16);
      for (int i = 0; i < n; i++) {
        if (!infos[i].valid_data) continue;
        if (count++ == 0) printf("first sample after %.2f s\n", (double)(dds_time() - start) / 1e9);
      }
      if (n > 0) dds_return_loan(endpoint, samples, n);
      dds_sleepfor(DDS_MSECS(20));
    }
  }
  printf("matched %u\n%s %d\n", matched, pub ? "wrote" : "received", count);
  dds_delete(participant);
  return 0;
}
