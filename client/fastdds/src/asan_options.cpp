// Built only with GRASPD_SANITIZE. Fast DDS 2.9.1 (Debian) deletes an RTPSReader member through a
// pointer to a smaller type (~RTPSReader, seen when a participant deletes its readers), which
// AddressSanitizer reports as new-delete-type-mismatch and aborts on. That is in the library, not
// in this client, so the check is off for this executable only; every other check stays on.
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
