/* A third-party subscriber: prints datri's fused estimates, built from idl/datri.idl with
 * Cyclone DDS's idlc and nothing of datri's code (build lines in idl/examples/README.md). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "datri.h"
#include "dds/dds.h"

int main(int argc, char** argv) {
  if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
    printf("usage: %s [DOMAIN_ID]  prints datri/target_estimate samples (default domain 0)\n",
           argv[0]);
    return 0;
  }
  if (argc > 2 || (argc == 2 && (argv[1][0] < '0' || argv[1][0] > '9'))) {
    fprintf(stderr, "%s: DOMAIN_ID must be a number (see --help)\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = argc == 2 ? (dds_domainid_t)atoi(argv[1]) : 0;
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  /* The topic name and type are the topic table's (idl/README.md); a best-effort reader
   * matches the estimator's best-effort writer. */
  const dds_entity_t topic = dds_create_topic(participant, &datri_TargetEstimate_desc,
                                              "datri/target_estimate", NULL, NULL);
  const dds_entity_t reader = dds_create_reader(participant, topic, NULL, NULL);
  if (topic < 0 || reader < 0) {
    fprintf(stderr, "cannot create the topic or the reader\n");
    return 1;
  }
  void* samples[1] = {NULL};
  dds_sample_info_t info;
  for (;;) {
    if (dds_take(reader, samples, &info, 1, 1) > 0 && info.valid_data) {
      const datri_TargetEstimate* e = samples[0];
      printf("episode %u step %u valid %d p_W %.2f %.2f %.2f sqrt_trace %.3f m\n", e->episode_id,
             e->step, e->valid, e->p_W[0], e->p_W[1], e->p_W[2], e->sqrt_trace);
      fflush(stdout);
      dds_return_loan(reader, samples, 1);
    } else {
      dds_sleepfor(DDS_MSECS(10));
    }
  }
}
