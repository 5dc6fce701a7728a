/* svc_dds: the DDS helpers every service shares: the check pattern, participants with their
 * configuration (plain or secured), the QoS of each topic class, topics, readers and writers. */
#include "svc_dds.h"
#include "hx_install.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

/* the shipped Cyclone configuration, found from the executable (hx_install: the data directory
 * of the prefix it is installed in, or the copy in the build tree) */
#define SVC_DEFAULT_DDS_CONFIG "config/cyclonedds-loopback.xml"

void svc_exit_setup(void)
{
  /* no exit handlers: with DDS Security on, OpenSSL's would free its state while Cyclone's
   * threads (still running, the domain not deleted) encrypt with it, and crash the process */
  fflush(NULL);
  _exit(SVC_EXIT_SETUP);
}

void svc_participant_delete(dds_entity_t pp)
{
  dds_entity_t dom = dds_get_parent(pp);
  /* the domain, and with it the participant: deleting only the participant leaves the domain's
   * threads running into exit() (see svc_exit_setup) */
  dds_delete(dom > 0 ? dom : pp);
}

dds_entity_t svc_check_rc(const char *prog, dds_entity_t rc, const char *what, const char *file,
                          int line)
{
  if (rc < 0) {
    fprintf(stderr, "%s: fatal: %s: %s (%s:%d)\n", prog, what, dds_strretcode(-rc), file, line);
    svc_exit_setup();
  }
  return rc;
}

/* the configuration file of identity `role` in the --secure set (malloc'd "file://" URI); exits
 * naming the file if it is not there or not readable */
static char *svc_secure_config(const svc_args *a, const char *role)
{
  char *file = malloc(strlen(a->secure) + strlen(role) + 8), *abs, *res;
  FILE *f;
  sprintf(file, "%s/%s.xml", a->secure, role);
  if (!(f = fopen(file, "r")) || !(abs = realpath(file, NULL))) {
    svc_log(a->prog, "fatal: --secure %s: %s: %s (make the set with `hexsim security init %s`)",
            a->secure, file, strerror(errno), a->secure);
    svc_exit_setup();
  }
  fclose(f);
  free(file);
  res = malloc(strlen(abs) + 8);
  sprintf(res, "file://%s", abs);
  free(abs);
  return res;
}

/* the configuration to use: --secure DIR/role.xml, else --dds-config, else $CYCLONEDDS_URI, else
 * the shipped file (malloc'd) */
static char *svc_dds_config(const svc_args *a, const char *role)
{
  const char *file = a->dds_config;
  const char *env = getenv("CYCLONEDDS_URI");
  char *res, *abs, shipped[PATH_MAX];
  if (a->secure)
    return svc_secure_config(a, role);
  if (!file && env && *env)
    return strdup(env);
  if (!file && hx_install_find_data(SVC_DEFAULT_DDS_CONFIG, shipped, sizeof(shipped)) != 0) {
    svc_log(a->prog, "fatal: no shipped DDS configuration %s beside this executable's prefix "
            "(pass --dds-config FILE or set CYCLONEDDS_URI)", SVC_DEFAULT_DDS_CONFIG);
    svc_exit_setup();
  }
  if (!file)
    file = shipped;
  if (!(abs = realpath(file, NULL))) {
    svc_log(a->prog, "fatal: DDS configuration %s: %s%s", file, strerror(errno),
            a->dds_config ? "" : " (the shipped default; pass --dds-config FILE or set CYCLONEDDS_URI)");
    svc_exit_setup();
  }
  res = malloc(strlen(abs) + 8);
  sprintf(res, "file://%s", abs);
  free(abs);
  return res;
}

/* the file named by <tag>file:PATH</tag> in a secured configuration's text, into path; 0 or -1 */
static int svc_secure_file(const char *xml, const char *tag, char *path, size_t len)
{
  char open_tag[64];
  snprintf(open_tag, sizeof(open_tag), "<%s>file:", tag);
  const char *s = strstr(xml, open_tag), *e;
  if (!s || !(e = strchr(s += strlen(open_tag), '<')) || (size_t)(e - s) >= len)
    return -1;
  memcpy(path, s, (size_t)(e - s));
  path[e - s] = 0;
  return 0;
}

/* the last OpenSSL error as text, "" if none */
static const char *svc_ssl_reason(char *buf, size_t len)
{
  unsigned long e = ERR_get_error(), last = e;
  while (e) {
    last = e;
    e = ERR_get_error();
  }
  buf[0] = 0;
  if (last)
    ERR_error_string_n(last, buf, len);
  return buf;
}

/* a store holding the CA certificate in file ca; NULL after a message into why */
static X509_STORE *svc_ca_store(const char *ca, char *why, size_t len)
{
  X509_STORE *st = X509_STORE_new();
  if (!st || X509_STORE_load_file(st, ca) != 1) {
    char r[256];
    snprintf(why, len, "%s: not a CA certificate (%s)", ca, svc_ssl_reason(r, sizeof(r)));
    X509_STORE_free(st);
    return NULL;
  }
  return st;
}

/* check a signed document (governance or permissions) against the CA in file ca; 0, or -1 with
 * the file named in why */
static int svc_check_p7s(const char *doc, const char *ca, char *why, size_t len)
{
  BIO *in = BIO_new_file(doc, "r"), *content = NULL;
  PKCS7 *p7 = in ? SMIME_read_PKCS7(in, &content) : NULL;
  X509_STORE *st = p7 ? svc_ca_store(ca, why, len) : NULL;
  char r[256];
  int ok = 0;
  if (!in)
    snprintf(why, len, "%s: %s", doc, strerror(errno));
  else if (!p7)
    snprintf(why, len, "%s: not an S/MIME signed document (%s)", doc, svc_ssl_reason(r, sizeof(r)));
  else if (st && PKCS7_verify(p7, NULL, st, content, NULL, 0) != 1)
    snprintf(why, len, "%s: its signature does not verify against %s (%s): altered or signed by "
             "another CA", doc, ca, svc_ssl_reason(r, sizeof(r)));
  else
    ok = st != NULL;
  X509_STORE_free(st);
  PKCS7_free(p7);
  BIO_free(content);
  BIO_free(in);
  return ok ? 0 : -1;
}

/* check an identity certificate against its CA and its private key; 0, or -1 with why */
static int svc_check_identity(const char *cert, const char *ca, const char *key, char *why,
                              size_t len)
{
  FILE *f = fopen(cert, "r");
  X509 *x = f ? PEM_read_X509(f, NULL, NULL, NULL) : NULL;
  X509_STORE *st = x ? svc_ca_store(ca, why, len) : NULL;
  X509_STORE_CTX *ctx = st ? X509_STORE_CTX_new() : NULL;
  FILE *k = NULL;
  EVP_PKEY *pk = NULL;
  int ok = 0;
  char r[256];
  if (f)
    fclose(f);
  if (!x)
    snprintf(why, len, "%s: %s", cert, f ? "not a PEM certificate" : strerror(errno));
  else if (ctx && (X509_STORE_CTX_init(ctx, st, x, NULL) != 1 || X509_verify_cert(ctx) != 1))
    snprintf(why, len, "%s: does not verify against %s (%s)", cert, ca,
             X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx)));
  else if (ctx && (!(k = fopen(key, "r")) || !(pk = PEM_read_PrivateKey(k, NULL, NULL, NULL))))
    snprintf(why, len, "%s: %s", key, k ? "not a PEM private key" : strerror(errno));
  else if (ctx && X509_check_private_key(x, pk) != 1)
    snprintf(why, len, "%s: not the key of %s (%s)", key, cert, svc_ssl_reason(r, sizeof(r)));
  else
    ok = ctx != NULL;
  if (k)
    fclose(k);
  EVP_PKEY_free(pk);
  X509_STORE_CTX_free(ctx);
  X509_STORE_free(st);
  X509_free(x);
  return ok ? 0 : -1;
}

/* after a secured participant failed: which file of the set in configuration cfg (a path) is
 * wrong, into why ("" if none is found wrong) */
static void svc_secure_diagnose(const char *cfg, char *why, size_t len)
{
  char xml[16384], ca[1024], cert[1024], key[1024], pca[1024], gov[1024], perm[1024];
  FILE *f = fopen(cfg, "r");
  size_t n = f ? fread(xml, 1, sizeof(xml) - 1, f) : 0;
  why[0] = 0;
  if (f)
    fclose(f);
  xml[n] = 0;
  if (svc_secure_file(xml, "IdentityCA", ca, sizeof(ca)) < 0 ||
      svc_secure_file(xml, "IdentityCertificate", cert, sizeof(cert)) < 0 ||
      svc_secure_file(xml, "PrivateKey", key, sizeof(key)) < 0 ||
      svc_secure_file(xml, "PermissionsCA", pca, sizeof(pca)) < 0 ||
      svc_secure_file(xml, "Governance", gov, sizeof(gov)) < 0 ||
      svc_secure_file(xml, "Permissions", perm, sizeof(perm)) < 0) {
    snprintf(why, len, "%s does not name every file of a DDS Security set (IdentityCA, "
             "IdentityCertificate, PrivateKey, PermissionsCA, Governance, Permissions)", cfg);
    return;
  }
  if (svc_check_identity(cert, ca, key, why, len) == 0 && svc_check_p7s(gov, pca, why, len) == 0)
    svc_check_p7s(perm, pca, why, len);
}

dds_entity_t svc_participant(const svc_args *a, const char *role)
{
  char *cfg = svc_dds_config(a, role);
  dds_entity_t dom = dds_create_domain((dds_domainid_t)a->domain, cfg), pp;
  if (dom < 0) {
    svc_log(a->prog, "fatal: DDS domain %d with configuration %s: %s", a->domain, cfg,
            dds_strretcode(-dom));
    free(cfg);
    svc_exit_setup();
  }
  /* the security plugins load (and check the identity, the CA and the signed documents) only
   * when the participant is made: Cyclone has logged its reason on stderr by then */
  if ((pp = dds_create_participant((dds_domainid_t)a->domain, NULL, NULL)) < 0) {
    char why[4096];
    if (a->secure)
      svc_secure_diagnose(cfg + 7, why, sizeof(why));
    if (a->secure && why[0])
      svc_log(a->prog, "fatal: DDS Security did not initialise with %s as %s: %s", cfg + 7, role, why);
    else if (a->secure)
      svc_log(a->prog, "fatal: DDS Security did not initialise with %s as %s: %s (Cyclone's reason, "
              "if any, is above)", cfg + 7, role, dds_strretcode(-pp));
    else
      svc_log(a->prog, "fatal: dds_create_participant with configuration %s: %s", cfg,
              dds_strretcode(-pp));
    free(cfg);
    svc_exit_setup();
  }
  free(cfg);
  return pp;
}

/* QoS of a topic class; depth > 0 makes a keep-last writer history of that depth (caller deletes) */
static dds_qos_t *svc_qos(svc_qos_class cls, int depth)
{
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  if (cls == SVC_QOS_STATE) {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(2));
  } else {
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    if (depth > 0)
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
    else
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  }
  return q;
}

/* QoS of a publisher or subscriber: the run's partition, "hexsim.<run_id>.<instance>" once the
 * launch is known, "hexsim.<run_id>" (RunParams) before (caller deletes) */
static dds_qos_t *svc_partition_qos(const svc_args *a)
{
  dds_qos_t *q = dds_create_qos();
  char partition[96];
  if (a->instance)
    snprintf(partition, sizeof(partition), "hexsim.%s.%016llx", a->run_id,
             (unsigned long long)a->instance);
  else
    snprintf(partition, sizeof(partition), "hexsim.%s", a->run_id);
  dds_qset_partition1(q, partition);
  return q;
}

dds_entity_t svc_topic(const svc_args *a, dds_entity_t pp, const dds_topic_descriptor_t *desc,
                       const char *name, svc_qos_class cls)
{
  dds_qos_t *q = svc_qos(cls, 0);
  dds_entity_t t = dds_create_topic(pp, desc, name, q, NULL);
  dds_delete_qos(q);
  return SVC_CHECK(a->prog, t, name);
}

dds_entity_t svc_reader(const svc_args *a, dds_entity_t pp, dds_entity_t topic, svc_qos_class cls,
                        const dds_listener_t *listener)
{
  dds_qos_t *pq = svc_partition_qos(a);
  dds_entity_t sub = dds_create_subscriber(pp, pq, NULL);
  dds_qos_t *q = svc_qos(cls, 0);
  dds_entity_t rd;
  dds_delete_qos(pq);
  SVC_CHECK(a->prog, sub, "dds_create_subscriber");
  rd = dds_create_reader(sub, topic, q, listener);
  dds_delete_qos(q);
  return SVC_CHECK(a->prog, rd, "dds_create_reader");
}

dds_entity_t svc_writer(const svc_args *a, dds_entity_t pp, dds_entity_t topic, svc_qos_class cls,
                        int depth)
{
  dds_qos_t *pq = svc_partition_qos(a);
  dds_entity_t pub = dds_create_publisher(pp, pq, NULL);
  dds_qos_t *q = svc_qos(cls, depth);
  dds_entity_t wr;
  dds_delete_qos(pq);
  SVC_CHECK(a->prog, pub, "dds_create_publisher");
  wr = dds_create_writer(pub, topic, q, NULL);
  dds_delete_qos(q);
  return SVC_CHECK(a->prog, wr, "dds_create_writer");
}

dds_listener_t *svc_data_listener(dds_on_data_available_fn fn, void *arg)
{
  dds_listener_t *l = dds_create_listener(arg);
  dds_lset_data_available(l, fn);
  return l;
}

dds_entity_t svc_reader_of(const svc_args *a, dds_entity_t pp, const dds_topic_descriptor_t *desc,
                           const char *name, svc_qos_class cls, dds_on_data_available_fn fn,
                           void *arg)
{
  dds_listener_t *l = fn ? svc_data_listener(fn, arg) : NULL;
  dds_entity_t rd = svc_reader(a, pp, svc_topic(a, pp, desc, name, cls), cls, l);
  if (l)
    dds_delete_listener(l);
  return rd;
}

dds_entity_t svc_writer_of(const svc_args *a, dds_entity_t pp, const dds_topic_descriptor_t *desc,
                           const char *name, svc_qos_class cls, int depth)
{
  return svc_writer(a, pp, svc_topic(a, pp, desc, name, cls), cls, depth);
}

int svc_take(dds_entity_t rd, void *buf, size_t elem_size, int max, dds_sample_info_t *info)
{
  void *ptr[SVC_TAKE_MAX];
  if (max > SVC_TAKE_MAX)
    max = SVC_TAKE_MAX;
  for (int i = 0; i < max; i++)
    ptr[i] = (char *)buf + (size_t)i * elem_size;
  return dds_take(rd, ptr, info, (size_t)max, (uint32_t)max);
}

int svc_take_loan(dds_entity_t rd, void **ptr, dds_sample_info_t *info)
{
  for (int i = 0; i < SVC_TAKE_MAX; i++)
    ptr[i] = NULL;
  return dds_take(rd, ptr, info, SVC_TAKE_MAX, SVC_TAKE_MAX);
}
