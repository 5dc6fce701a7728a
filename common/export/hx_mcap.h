/* hx_mcap: an MCAP file writer (the MCAP format, version 0: magic, header, data section of
 * schema, channel and zstd-compressed chunk records with their message indexes, data end with
 * the data section's CRC, then a summary section of schemas, channels, statistics and chunk
 * indexes, its summary offsets, and the footer with the summary's CRC).
 *
 * Schemas and channels are defined before the messages that use them; messages go in log-time
 * order into chunks of about HX_MCAP_CHUNK bytes. Every write is checked: the first failure
 * sticks and hx_mcap_close reports it.
 */
#ifndef HX_MCAP_H
#define HX_MCAP_H

#include <stddef.h>
#include <stdint.h>

#define HX_MCAP_CHUNK (1u << 20)   /* bytes of uncompressed records per chunk */

typedef struct hx_mcap hx_mcap;

/* create the file (truncated); compression "zstd" or "" (none); the header names `library`.
 * NULL with a message in err */
hx_mcap *hx_mcap_open(const char *path, const char *compression, const char *library, char *err,
                      size_t errlen);
/* define a schema (name as the viewer knows it, encoding such as "jsonschema", its text);
 * its id (>= 1), or -1 */
int hx_mcap_schema(hx_mcap *m, const char *name, const char *encoding, const char *data);
/* define a channel (topic, schema id, message encoding such as "json"); its id (>= 0), or -1 */
int hx_mcap_channel(hx_mcap *m, const char *topic, int schema_id, const char *encoding);
/* one message on a channel at log time t_ns (ns; also its publish time); 0, or -1 */
int hx_mcap_message(hx_mcap *m, int channel, uint64_t t_ns, const void *data, size_t len);
/* write the last chunk, the summary and the footer, and close; 0, or -1 with a message in err
 * if any write failed (the handle is freed either way) */
int hx_mcap_close(hx_mcap *m, char *err, size_t errlen);

/* CRC-32 (ISO-HDLC, as zlib) of n bytes, continuing from crc (0 to start) */
uint32_t hx_crc32(uint32_t crc, const void *data, size_t n);

#endif
