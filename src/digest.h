/* digest.h — SHA-256 of the inputs a run came from (SPEC §10: every output
 * records its model source and its digest). Nettle's implementation
 * (Debian nettle-dev), not our own. */
#ifndef EVA_DIGEST_H
#define EVA_DIGEST_H

#include <stddef.h>

#define DIGEST_HEX_LEN 64 /* hex characters of a SHA-256, without the NUL */

/* SHA-256 of data[0..n) as 64 lower-case hex digits and a NUL, as
 * sha256sum prints it. */
void digest_sha256_hex(const void *data, size_t n, char out[DIGEST_HEX_LEN + 1]);

#endif
