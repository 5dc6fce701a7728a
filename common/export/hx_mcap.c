/* hx_mcap: an MCAP writer (see the header), from the MCAP specification. */
#include "hx_mcap.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zstd.h>

enum {
  OP_HEADER = 0x01, OP_FOOTER = 0x02, OP_SCHEMA = 0x03, OP_CHANNEL = 0x04, OP_MESSAGE = 0x05,
  OP_CHUNK = 0x06, OP_MESSAGE_INDEX = 0x07, OP_CHUNK_INDEX = 0x08, OP_STATISTICS = 0x0B,
  OP_SUMMARY_OFFSET = 0x0E, OP_DATA_END = 0x0F
};
static const uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

#define MAX_CHANNELS 64
#define MAX_SCHEMAS 64

/* a growable byte buffer */
typedef struct {
  uint8_t *p;     /* bytes */
  size_t n, cap;  /* used, allocated */
  int oom;        /* 1 after an allocation failed */
} buf;

/* one message's entry in the open chunk's index */
typedef struct {
  uint16_t channel;    /* its channel */
  uint64_t t;          /* ns, log time */
  uint64_t offset;     /* bytes, offset of its record in the chunk's uncompressed records */
} entry;

/* what the summary says of one written chunk */
typedef struct {
  uint64_t t0, t1;               /* ns, message start and end times */
  uint64_t start, length;        /* bytes: offset and length of the chunk record in the file */
  uint64_t index_offset[MAX_CHANNELS]; /* offset of each channel's message index record, 0: none */
  uint64_t index_length;         /* bytes of its message index records */
  uint64_t compressed, uncompressed; /* bytes of its records, compressed and not */
} chunk_info;

struct hx_mcap {
  FILE *f;                       /* the file */
  int error;                     /* errno of the first failure, 0 if none */
  uint64_t pos;                  /* bytes written */
  uint32_t crc;                  /* CRC of every byte written (the data section's until data end) */
  char compression[8];           /* "zstd" or "" */
  buf schemas, channels;         /* their records, repeated in the summary */
  int n_schemas, n_channels;     /* defined so far */
  buf chunk;                     /* the open chunk's uncompressed records */
  entry *idx;                    /* its messages */
  size_t n_idx, cap_idx;         /* used, allocated */
  uint64_t chunk_t0, chunk_t1;   /* ns, its message start and end times */
  chunk_info *chunks;            /* every chunk written */
  size_t n_chunks, cap_chunks;   /* used, allocated */
  uint64_t n_messages;           /* messages in all */
  uint64_t per_channel[MAX_CHANNELS]; /* messages of each channel */
  uint64_t t_first, t_last;      /* ns, first and last message times */
  uint32_t seq[MAX_CHANNELS];    /* next sequence number of each channel */
};

/* ---- CRC-32 ---- */

uint32_t hx_crc32(uint32_t crc, const void *data, size_t n)
{
  static uint32_t table[256];
  if (!table[1])
    for (uint32_t i = 0; i < 256; i++) {
      uint32_t c = i;
      for (int k = 0; k < 8; k++)
        c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      table[i] = c;
    }
  const uint8_t *p = data;
  crc = ~crc;
  while (n--)
    crc = table[(crc ^ *p++) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

/* ---- little-endian fields ---- */

/* room for k more bytes; 0 or -1 */
static int buf_room(buf *b, size_t k)
{
  if (b->n + k <= b->cap)
    return 0;
  size_t cap = b->cap ? b->cap : 4096;
  while (cap < b->n + k)
    cap *= 2;
  uint8_t *p = realloc(b->p, cap);
  if (!p) {
    b->oom = 1;
    return -1;
  }
  b->p = p;
  b->cap = cap;
  return 0;
}

/* append n bytes */
static void put(buf *b, const void *data, size_t n)
{
  if (n && buf_room(b, n) == 0) {
    memcpy(b->p + b->n, data, n);
    b->n += n;
  }
}

/* append an unsigned integer of `size` bytes, little-endian */
static void put_le(buf *b, uint64_t v, int size)
{
  uint8_t le[8];
  for (int i = 0; i < size; i++)
    le[i] = (uint8_t)(v >> (8 * i));
  put(b, le, (size_t)size);
}

/* overwrite 8 bytes at offset at with v (a length known only afterwards) */
static void set_u64(buf *b, size_t at, uint64_t v)
{
  for (int i = 0; i < 8 && !b->oom; i++)
    b->p[at + (size_t)i] = (uint8_t)(v >> (8 * i));
}

/* append a string: uint32 length, then its bytes */
static void put_str(buf *b, const char *s)
{
  size_t n = strlen(s);
  put_le(b, n, 4);
  put(b, s, n);
}

/* begin a record: opcode and a length to fill in with rec_end; returns where the length is */
static size_t rec_begin(buf *b, int op)
{
  put_le(b, (uint64_t)op, 1);
  size_t at = b->n;
  put_le(b, 0, 8);
  return at;
}

/* end a record begun at `at` */
static void rec_end(buf *b, size_t at)
{
  set_u64(b, at, b->n - at - 8);
}

/* ---- the file ---- */

/* write bytes to the file, keeping the offset and the running CRC */
static void emit(hx_mcap *m, const void *data, size_t n)
{
  if (m->error || n == 0)
    return;
  if (fwrite(data, 1, n, m->f) != n) {
    m->error = errno ? errno : EIO;
    return;
  }
  m->crc = hx_crc32(m->crc, data, n);
  m->pos += n;
}

/* write a buffer's bytes and empty it */
static void emit_buf(hx_mcap *m, buf *b)
{
  if (b->oom && !m->error)
    m->error = ENOMEM;
  emit(m, b->p, b->n);
  b->n = 0;
}

hx_mcap *hx_mcap_open(const char *path, const char *compression, const char *library, char *err,
                      size_t errlen)
{
  hx_mcap *m = calloc(1, sizeof(*m));
  if (!m || (strcmp(compression, "zstd") != 0 && compression[0])) {
    snprintf(err, errlen, "%s", m ? "compression: \"zstd\" or none" : "out of memory");
    free(m);
    return NULL;
  }
  snprintf(m->compression, sizeof(m->compression), "%s", compression);
  if (!(m->f = fopen(path, "wb"))) {
    snprintf(err, errlen, "%s: %s", path, strerror(errno));
    free(m);
    return NULL;
  }
  buf b = {0};
  emit(m, magic, sizeof(magic));
  size_t at = rec_begin(&b, OP_HEADER);
  put_str(&b, "");            /* profile: none */
  put_str(&b, library);
  rec_end(&b, at);
  emit_buf(m, &b);
  free(b.p);
  return m;
}

/* write the open chunk (compressed), then its message indexes; note it for the summary */
static void flush_chunk(hx_mcap *m)
{
  if (m->n_idx == 0)
    return;
  if (m->n_chunks == m->cap_chunks) {
    size_t cap = m->cap_chunks ? 2 * m->cap_chunks : 16;
    chunk_info *c = realloc(m->chunks, cap * sizeof(*c));
    if (!c) {
      m->error = ENOMEM;
      return;
    }
    m->chunks = c;
    m->cap_chunks = cap;
  }
  chunk_info *ci = &m->chunks[m->n_chunks++];
  memset(ci, 0, sizeof(*ci));
  ci->t0 = m->chunk_t0;
  ci->t1 = m->chunk_t1;
  ci->uncompressed = m->chunk.n;
  uint32_t crc = hx_crc32(0, m->chunk.p, m->chunk.n);
  buf data = {0}, rec = {0};
  if (m->compression[0]) {
    size_t bound = ZSTD_compressBound(m->chunk.n);
    if (buf_room(&data, bound) == 0) {
      size_t z = ZSTD_compress(data.p, bound, m->chunk.p, m->chunk.n, 3);
      if (ZSTD_isError(z))
        m->error = EIO;
      else
        data.n = z;
    }
  } else {
    put(&data, m->chunk.p, m->chunk.n);
  }
  ci->compressed = data.n;
  ci->start = m->pos;
  size_t at = rec_begin(&rec, OP_CHUNK);
  put_le(&rec, ci->t0, 8);
  put_le(&rec, ci->t1, 8);
  put_le(&rec, ci->uncompressed, 8);
  put_le(&rec, crc, 4);
  put_str(&rec, m->compression);
  put_le(&rec, data.n, 8);
  put(&rec, data.p, data.n);
  rec_end(&rec, at);
  ci->length = rec.n;
  emit_buf(m, &rec);
  /* one message index per channel with messages in the chunk, in channel order */
  uint64_t index_start = m->pos;
  for (int ch = 0; ch < m->n_channels; ch++) {
    size_t count = 0;
    for (size_t i = 0; i < m->n_idx; i++)
      count += m->idx[i].channel == ch;
    if (count == 0)
      continue;
    ci->index_offset[ch] = m->pos;
    at = rec_begin(&rec, OP_MESSAGE_INDEX);
    put_le(&rec, (uint64_t)ch, 2);
    put_le(&rec, count * 16, 4);
    for (size_t i = 0; i < m->n_idx; i++)
      if (m->idx[i].channel == ch) {
        put_le(&rec, m->idx[i].t, 8);
        put_le(&rec, m->idx[i].offset, 8);
      }
    rec_end(&rec, at);
    emit_buf(m, &rec);
  }
  ci->index_length = m->pos - index_start;
  free(data.p);
  free(rec.p);
  m->chunk.n = 0;
  m->n_idx = 0;
}

/* a schema or channel record: written at once (after the open chunk) and kept for the summary */
static void emit_definition(hx_mcap *m, buf *keep, const buf *rec)
{
  flush_chunk(m);
  put(keep, rec->p, rec->n);
  if (rec->oom)
    keep->oom = 1;
  emit(m, rec->p, rec->n);
}

int hx_mcap_schema(hx_mcap *m, const char *name, const char *encoding, const char *data)
{
  if (m->n_schemas >= MAX_SCHEMAS)
    return -1;
  int id = ++m->n_schemas;
  buf rec = {0};
  size_t at = rec_begin(&rec, OP_SCHEMA);
  put_le(&rec, (uint64_t)id, 2);
  put_str(&rec, name);
  put_str(&rec, encoding);
  put_str(&rec, data);   /* bytes: uint32 length and the text */
  rec_end(&rec, at);
  emit_definition(m, &m->schemas, &rec);
  free(rec.p);
  return id;
}

int hx_mcap_channel(hx_mcap *m, const char *topic, int schema_id, const char *encoding)
{
  if (m->n_channels >= MAX_CHANNELS || schema_id < 0 || schema_id > m->n_schemas)
    return -1;
  int id = m->n_channels++;
  buf rec = {0};
  size_t at = rec_begin(&rec, OP_CHANNEL);
  put_le(&rec, (uint64_t)id, 2);
  put_le(&rec, (uint64_t)schema_id, 2);
  put_str(&rec, topic);
  put_str(&rec, encoding);
  put_le(&rec, 0, 4);    /* metadata: an empty map */
  rec_end(&rec, at);
  emit_definition(m, &m->channels, &rec);
  free(rec.p);
  return id;
}

int hx_mcap_message(hx_mcap *m, int channel, uint64_t t_ns, const void *data, size_t len)
{
  if (channel < 0 || channel >= m->n_channels)
    return -1;
  if (m->n_idx == m->cap_idx) {
    size_t cap = m->cap_idx ? 2 * m->cap_idx : 1024;
    entry *e = realloc(m->idx, cap * sizeof(*e));
    if (!e) {
      m->error = ENOMEM;
      return -1;
    }
    m->idx = e;
    m->cap_idx = cap;
  }
  if (m->n_idx == 0)
    m->chunk_t0 = m->chunk_t1 = t_ns;
  m->chunk_t0 = t_ns < m->chunk_t0 ? t_ns : m->chunk_t0;
  m->chunk_t1 = t_ns > m->chunk_t1 ? t_ns : m->chunk_t1;
  m->idx[m->n_idx++] = (entry){(uint16_t)channel, t_ns, m->chunk.n};
  size_t at = rec_begin(&m->chunk, OP_MESSAGE);
  put_le(&m->chunk, (uint64_t)channel, 2);
  put_le(&m->chunk, m->seq[channel]++, 4);
  put_le(&m->chunk, t_ns, 8);
  put_le(&m->chunk, t_ns, 8);
  put(&m->chunk, data, len);
  rec_end(&m->chunk, at);
  if (m->n_messages == 0 || t_ns < m->t_first)
    m->t_first = t_ns;
  if (m->n_messages == 0 || t_ns > m->t_last)
    m->t_last = t_ns;
  m->n_messages++;
  m->per_channel[channel]++;
  if (m->chunk.oom)
    m->error = ENOMEM;
  if (m->chunk.n >= HX_MCAP_CHUNK)
    flush_chunk(m);
  return m->error ? -1 : 0;
}

/* the summary's statistics record */
static void put_statistics(const hx_mcap *m, buf *b)
{
  size_t at = rec_begin(b, OP_STATISTICS);
  put_le(b, m->n_messages, 8);
  put_le(b, (uint64_t)m->n_schemas, 2);
  put_le(b, (uint64_t)m->n_channels, 4);
  put_le(b, 0, 4);   /* attachments */
  put_le(b, 0, 4);   /* metadata */
  put_le(b, m->n_chunks, 4);
  put_le(b, m->t_first, 8);
  put_le(b, m->t_last, 8);
  put_le(b, (uint64_t)m->n_channels * 10, 4);
  for (int ch = 0; ch < m->n_channels; ch++) {
    put_le(b, (uint64_t)ch, 2);
    put_le(b, m->per_channel[ch], 8);
  }
  rec_end(b, at);
}

/* one chunk index record */
static void put_chunk_index(const hx_mcap *m, const chunk_info *ci, buf *b)
{
  int n = 0;
  for (int ch = 0; ch < m->n_channels; ch++)
    n += ci->index_offset[ch] != 0;
  size_t at = rec_begin(b, OP_CHUNK_INDEX);
  put_le(b, ci->t0, 8);
  put_le(b, ci->t1, 8);
  put_le(b, ci->start, 8);
  put_le(b, ci->length, 8);
  put_le(b, (uint64_t)n * 10, 4);
  for (int ch = 0; ch < m->n_channels; ch++)
    if (ci->index_offset[ch]) {
      put_le(b, (uint64_t)ch, 2);
      put_le(b, ci->index_offset[ch], 8);
    }
  put_le(b, ci->index_length, 8);
  put_str(b, m->compression);
  put_le(b, ci->compressed, 8);
  put_le(b, ci->uncompressed, 8);
  rec_end(b, at);
}

/* one group of the summary (its records in b) and its summary offset record in offsets */
static void emit_group(hx_mcap *m, int op, buf *b, buf *offsets)
{
  if (b->n == 0)
    return;
  size_t at = rec_begin(offsets, OP_SUMMARY_OFFSET);
  put_le(offsets, (uint64_t)op, 1);
  put_le(offsets, m->pos, 8);
  put_le(offsets, b->n, 8);
  rec_end(offsets, at);
  emit_buf(m, b);
}

int hx_mcap_close(hx_mcap *m, char *err, size_t errlen)
{
  buf b = {0}, offsets = {0};
  flush_chunk(m);
  /* data end: the CRC of everything so far */
  size_t at = rec_begin(&b, OP_DATA_END);
  put_le(&b, m->crc, 4);
  rec_end(&b, at);
  emit_buf(m, &b);
  uint64_t summary_start = m->pos;
  m->crc = 0;   /* from here: the summary's CRC */
  emit_group(m, OP_SCHEMA, &m->schemas, &offsets);
  emit_group(m, OP_CHANNEL, &m->channels, &offsets);
  put_statistics(m, &b);
  emit_group(m, OP_STATISTICS, &b, &offsets);
  for (size_t i = 0; i < m->n_chunks; i++)
    put_chunk_index(m, &m->chunks[i], &b);
  emit_group(m, OP_CHUNK_INDEX, &b, &offsets);
  uint64_t offsets_start = m->pos;
  emit_buf(m, &offsets);
  /* the footer: its length is its three fields; the CRC covers it up to its own field */
  put_le(&b, OP_FOOTER, 1);
  put_le(&b, 20, 8);
  put_le(&b, summary_start, 8);
  put_le(&b, offsets_start, 8);
  emit_buf(m, &b);
  put_le(&b, m->crc, 4);
  emit_buf(m, &b);
  emit(m, magic, sizeof(magic));
  int bad = m->error;
  if (fclose(m->f) != 0 && !bad)
    bad = errno ? errno : EIO;
  if (bad)
    snprintf(err, errlen, "writing the MCAP file failed: %s", strerror(bad));
  free(b.p);
  free(offsets.p);
  free(m->schemas.p);
  free(m->channels.p);
  free(m->chunk.p);
  free(m->idx);
  free(m->chunks);
  free(m);
  return bad ? -1 : 0;
}
