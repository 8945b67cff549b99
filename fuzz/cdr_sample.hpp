#pragma once
/// @file
/// Cyclone's receive path for one type, without the network: the bytes a remote writer puts in a
/// DATA submessage (the 4-byte encapsulation header, then the CDR of the sample) become a sample
/// through the very serdata functions a Cyclone reader uses (from_ser_iov checks the encoding and
/// normalises, that is validates, the CDR; to_sample deserialises it). The type's serdata
/// functions come from a real topic: one sample is written and taken back as serialised data on a
/// participant of the harness's own.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include "graspd/config/config.hpp"

namespace graspd::fuzz {

/// What the harness's participant runs on: graspd's built-in profile (loopback only), a domain
/// no test uses.
inline constexpr dds_domainid_t kFuzzDomain = 231;

template <class Sample>
class CdrSample {
 public:
  CdrSample(const dds_topic_descriptor_t& descriptor, const char* topic_name) : descriptor_(descriptor) {
    static const dds_entity_t domain = dds_create_domain(kFuzzDomain, Config{}.dds_xml().c_str());
    (void)domain;
    participant_ = check(dds_create_participant(kFuzzDomain, nullptr, nullptr), "participant");
    const dds_entity_t topic = check(dds_create_topic(participant_, &descriptor, topic_name, nullptr, nullptr), "topic");
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    const dds_entity_t reader = check(dds_create_reader(participant_, topic, qos, nullptr), "reader");
    const dds_entity_t writer = check(dds_create_writer(participant_, topic, qos, nullptr), "writer");
    dds_delete_qos(qos);
    Sample zero{};  // Cyclone writes null strings as empty ones
    check(dds_write(writer, &zero), "write");
    struct ddsi_serdata* taken = nullptr;
    dds_sample_info_t info;
    for (int tries = 0; tries < 1000 && dds_takecdr(reader, &taken, 1, &info, DDS_ANY_STATE) != 1; ++tries) {
      dds_sleepfor(DDS_MSECS(1));
    }
    if (!taken) fail("no sample came back to take the type from");
    type_ = ddsi_sertype_ref(taken->type);
    ddsi_serdata_unref(taken);
  }
  ~CdrSample() {
    release();
    ddsi_sertype_unref(const_cast<struct ddsi_sertype*>(type_));
    dds_delete(participant_);
  }
  CdrSample(const CdrSample&) = delete;
  CdrSample& operator=(const CdrSample&) = delete;

  /// The sample these bytes make, or null where a Cyclone reader would drop them (an encoding
  /// other than plain or XCDR2 CDR, or CDR that does not match the type). Valid until the next call.
  const Sample* decode(const uint8_t* bytes, size_t size) {
    release();
    if (size < 4) return nullptr;
    // The encapsulation identifiers a reader of a plain data type accepts (DDSI-RTPS 10.2).
    const uint16_t identifier = static_cast<uint16_t>(bytes[0] << 8 | bytes[1]);
    if (identifier != 0x0000 && identifier != 0x0001 && identifier != 0x0006 && identifier != 0x0007 &&
        identifier != 0x0008 && identifier != 0x0009) {
      return nullptr;
    }
    // A copy the size of the input: the serdata is built from the iov, nothing reads past it.
    buffer_.assign(bytes, bytes + size);
    ddsrt_iovec_t iov;
    iov.iov_base = buffer_.data();
    iov.iov_len = static_cast<ddsrt_iov_len_t>(buffer_.size());
    struct ddsi_serdata* data = ddsi_serdata_from_ser_iov(type_, SDK_DATA, 1, &iov, buffer_.size());
    if (!data) return nullptr;
    std::memset(&sample_, 0, sizeof sample_);
    const bool ok = ddsi_serdata_to_sample(data, &sample_, nullptr, nullptr);
    ddsi_serdata_unref(data);
    if (!ok) return nullptr;
    held_ = true;
    return &sample_;
  }

  /// The bytes a Cyclone writer sends for `sample` (header and CDR): the seed corpora.
  std::vector<uint8_t> encode(const Sample& sample) const {
    struct ddsi_serdata* data = ddsi_serdata_from_sample(type_, SDK_DATA, &sample);
    if (!data) fail("a seed sample could not be serialised");
    std::vector<uint8_t> bytes(ddsi_serdata_size(data));
    ddsi_serdata_to_ser(data, 0, bytes.size(), bytes.data());
    ddsi_serdata_unref(data);
    return bytes;
  }

 private:
  static dds_entity_t check(dds_entity_t e, const char* what) {
    if (e < 0) fail(what);
    return e;
  }
  [[noreturn]] static void fail(const char* what) {
    std::fprintf(stderr, "fuzz harness set-up failed: %s\n", what);
    std::abort();
  }
  void release() {
    if (held_) dds_sample_free(&sample_, &descriptor_, DDS_FREE_CONTENTS);
    held_ = false;
  }

  const dds_topic_descriptor_t& descriptor_;
  dds_entity_t participant_ = 0;
  const struct ddsi_sertype* type_ = nullptr;
  std::vector<uint8_t> buffer_;
  Sample sample_{};
  bool held_ = false;
};

}  // namespace graspd::fuzz
