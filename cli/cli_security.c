/* cli_security: `hexsim security init DIR`, a self-contained DDS Security set (CA, identities,
 * signed governance and permissions, per-service Cyclone configurations) made with openssl.
 */
#define _GNU_SOURCE
#include "cli.h"

#include <dds/dds.h>
#include <dlfcn.h>
#include <errno.h>
#include <getopt.h>
#include <libgen.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define CMD "security"
#define SEC_DAYS "3650"
#define SEC_MAX_HOSTS 32
#define SEC_DOMAIN_MAX 230 /* the highest domain id Cyclone 0.10's access control accepts */
#define SEC_PATH (PATH_MAX + 128) /* DIR/ and a file name of < 96 */

/* one identity: its name and the topics it writes and reads (NULL-terminated) */
typedef struct {
  const char *name;
  const char *pub[6];
  const char *sub[6];
} sec_identity;

/* the identities of a deployment, from docs/topics.md (the launcher only follows RunStatus, and
 * RunParams for the launch's instance; the clock reads RunParams for another launch's) */
static const sec_identity identities[] = {
  {"clock", {"hexsim_RunParams", "hexsim_RunStatus", "hexsim_StepGrant"},
   {"hexsim_StepAck_*", "hexsim_RunParams"}},
  {"plant", {"hexsim_StepAck_plant", "hexsim_VehicleState", "hexsim_PlantRecords"},
   {"hexsim_RunParams", "hexsim_RunStatus", "hexsim_StepGrant", "hexsim_ActuatorCommand",
    "hexsim_ArmMotion"}},
  {"arm", {"hexsim_StepAck_arm", "hexsim_ArmMotion", "hexsim_ArmStates"},
   {"hexsim_RunParams", "hexsim_RunStatus", "hexsim_StepGrant", "hexsim_PlantRecords"}},
  {"controller", {"hexsim_StepAck_controller", "hexsim_ActuatorCommand"},
   {"hexsim_RunParams", "hexsim_RunStatus", "hexsim_VehicleState"}},
  {"logger", {"hexsim_StepAck_logger"},
   {"hexsim_RunParams", "hexsim_RunStatus", "hexsim_PlantRecords", "hexsim_ArmStates"}},
  {"launcher", {NULL}, {"hexsim_RunStatus", "hexsim_RunParams"}},
};
#define N_IDENTITIES ((int)(sizeof identities / sizeof identities[0]))

/* the options of `security init` */
typedef struct {
  const char *dir;                  /* output directory as given */
  char abs[PATH_MAX];               /* its absolute path */
  int force;                        /* overwrite an existing set */
  const char *hosts[SEC_MAX_HOSTS]; /* peer addresses for discovery (none: loopback only) */
  int n_hosts;
  char hosts_buf[1024];             /* storage the hosts point into */
} sec_opts;

/* print the usage of the subcommand */
static void usage(FILE *out)
{
  fprintf(out,
          "usage: hexsim security init DIR [--force] [--hosts ADDR[,ADDR...]]\n"
          "\n"
          "Generate a self-contained DDS Security set for one deployment into DIR (created if\n"
          "missing), with the openssl command line:\n"
          "  ca.pem, ca_key.pem               the CA (EC prime256v1, self-signed)\n"
          "  SERVICE.pem, SERVICE_key.pem     an identity per service, CN=hexsim-SERVICE, signed\n"
          "                                   by the CA (clock plant arm controller logger launcher)\n"
          "  governance.xml, governance.p7s   authenticated participants only, everything encrypted\n"
          "  permissions.xml, permissions.p7s each service may write and read only its own topics\n"
          "  SERVICE.xml                      a Cyclone DDS configuration for that service, with\n"
          "                                   its <Security> section (absolute file: URIs into DIR)\n"
          "Keys are written 0600. `hexsim run SCENARIO --secure DIR` (or --secure DIR on a\n"
          "service) runs with it. See docs/security.md.\n"
          "\n"
          "  --force        replace an existing set in DIR\n"
          "  --hosts LIST   comma-separated addresses of the deployment's hosts: the\n"
          "                 configurations then discover those peers on any interface instead\n"
          "                 of staying on 127.0.0.1 (default: loopback only)\n"
          "\n"
          "exit status: 0 done, 1 failure (openssl, files), 4 usage error\n");
}

/* split the --hosts list into opts->hosts; 0, or -1 with a message */
static int parse_hosts(sec_opts *o, const char *text)
{
  if (strlen(text) >= sizeof o->hosts_buf) {
    cli_error(CMD, "--hosts: list too long");
    return -1;
  }
  strcpy(o->hosts_buf, text);
  o->n_hosts = 0;
  for (char *save = NULL, *t = strtok_r(o->hosts_buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
    if (o->n_hosts == SEC_MAX_HOSTS || strspn(t, "0123456789abcdefABCDEF.:-") != strlen(t)) {
      cli_error(CMD, "--hosts: '%s' is not an address (at most %d, digits, '.', ':')", t, SEC_MAX_HOSTS);
      return -1;
    }
    o->hosts[o->n_hosts++] = t;
  }
  if (o->n_hosts == 0) {
    cli_error(CMD, "--hosts: empty list");
    return -1;
  }
  return 0;
}

/* parse the arguments after `security init`; 0, 1 for --help, or -1 (usage error) */
static int parse_init(sec_opts *o, int argc, char **argv)
{
  static const struct option opts[] = {{"force", no_argument, NULL, 'f'},
                                       {"hosts", required_argument, NULL, 'H'},
                                       {"help", no_argument, NULL, 'h'},
                                       {NULL, 0, NULL, 0}};
  int c;
  optind = 1;
  while ((c = getopt_long(argc, argv, "fh", opts, NULL)) != -1) {
    if (c == 'h') return 1;
    if (c == 'f') o->force = 1;
    else if (c == 'H') { if (parse_hosts(o, optarg) < 0) return -1; }
    else return -1;
  }
  if (optind != argc - 1) {
    cli_error(CMD, "init takes exactly one DIR (see --help)");
    return -1;
  }
  o->dir = argv[optind];
  return 0;
}

/* path DIR/name into buf */
static const char *in_dir(const sec_opts *o, const char *name, char *buf, size_t len)
{
  snprintf(buf, len, "%s/%s", o->abs, name);
  return buf;
}

/* copy what the child wrote to the temporary file err onto stderr */
static void show_output(FILE *err)
{
  char buf[512];
  size_t n;
  rewind(err);
  while ((n = fread(buf, 1, sizeof buf, err)) > 0)
    fwrite(buf, 1, n, stderr);
}

/* run openssl with argv (argv[0] "openssl"), its output shown only if it fails; 0, or -1 with a message */
static int run_openssl(char *const argv[])
{
  FILE *err = tmpfile();
  pid_t pid = err ? fork() : -1;
  int st = 0;
  if (pid < 0) {
    cli_error(CMD, "cannot start openssl: %s", strerror(errno));
    if (err) fclose(err);
    return -1;
  }
  if (pid == 0) {
    dup2(fileno(err), STDOUT_FILENO);
    dup2(fileno(err), STDERR_FILENO);
    execvp("openssl", argv);
    fprintf(stderr, "hexsim %s: error: cannot run openssl: %s (scripts/install-deps installs it)\n",
            CMD, strerror(errno));
    _exit(127);
  }
  int bad = waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0;
  if (bad) {
    show_output(err);
    if (!(WIFEXITED(st) && WEXITSTATUS(st) == 127))
      cli_error(CMD, "openssl %s failed", argv[1]);
  }
  fclose(err);
  return bad ? -1 : 0;
}

/* make DIR/name readable by all (certificates and signed documents are public); 0 or -1 */
static int make_public(const sec_opts *o, const char *name)
{
  char path[SEC_PATH];
  if (chmod(in_dir(o, name, path, sizeof path), 0644) < 0) {
    cli_error(CMD, "chmod %s: %s", path, strerror(errno));
    return -1;
  }
  return 0;
}

/* make an EC prime256v1 key at path, mode 0600; 0 or -1 */
static int make_key(const char *path)
{
  char *argv[] = {"openssl", "genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1",
                  "-out", (char *)path, NULL};
  if (run_openssl(argv) < 0) return -1;
  if (chmod(path, 0600) < 0) {
    cli_error(CMD, "chmod %s: %s", path, strerror(errno));
    return -1;
  }
  return 0;
}

/* make the CA: key and self-signed certificate; 0 or -1 */
static int make_ca(const sec_opts *o)
{
  char key[SEC_PATH], crt[SEC_PATH];
  in_dir(o, "ca_key.pem", key, sizeof key);
  in_dir(o, "ca.pem", crt, sizeof crt);
  char *argv[] = {"openssl", "req", "-new", "-x509", "-sha256", "-days", SEC_DAYS, "-key", key,
                  "-subj", "/O=hexsim/CN=hexsim-ca", "-out", crt, NULL};
  return (make_key(key) < 0 || run_openssl(argv) < 0) ? -1 : make_public(o, "ca.pem");
}

/* make one identity: key, request, certificate signed by the CA; 0 or -1 */
static int make_identity(const sec_opts *o, const char *name)
{
  char key[SEC_PATH], csr[SEC_PATH], crt[SEC_PATH], file[96], subj[96];
  char ca[SEC_PATH], cakey[SEC_PATH], srl[SEC_PATH];
  snprintf(file, sizeof file, "%s_key.pem", name);
  in_dir(o, file, key, sizeof key);
  snprintf(file, sizeof file, "%s.csr", name);
  in_dir(o, file, csr, sizeof csr);
  snprintf(file, sizeof file, "%s.pem", name);
  in_dir(o, file, crt, sizeof crt);
  in_dir(o, "ca.pem", ca, sizeof ca);
  in_dir(o, "ca_key.pem", cakey, sizeof cakey);
  in_dir(o, "ca.srl", srl, sizeof srl);
  snprintf(subj, sizeof subj, "/CN=hexsim-%s", name);
  char *req[] = {"openssl", "req", "-new", "-sha256", "-key", key, "-subj", subj, "-out", csr, NULL};
  char *sign[] = {"openssl", "x509", "-req", "-sha256", "-days", SEC_DAYS, "-in", csr, "-CA", ca,
                  "-CAkey", cakey, "-CAserial", srl, "-CAcreateserial", "-out", crt, NULL};
  snprintf(file, sizeof file, "%s.pem", name);
  int rc = (make_key(key) < 0 || run_openssl(req) < 0 || run_openssl(sign) < 0) ? -1 : make_public(o, file);
  unlink(csr);
  return rc;
}

/* sign DIR/name.xml with the CA as S/MIME into DIR/name.p7s; 0 or -1 */
static int smime_sign(const sec_opts *o, const char *name)
{
  char in[SEC_PATH], out[SEC_PATH], ca[SEC_PATH], cakey[SEC_PATH], file[64];
  snprintf(file, sizeof file, "%s.xml", name);
  in_dir(o, file, in, sizeof in);
  snprintf(file, sizeof file, "%s.p7s", name);
  in_dir(o, file, out, sizeof out);
  in_dir(o, "ca.pem", ca, sizeof ca);
  in_dir(o, "ca_key.pem", cakey, sizeof cakey);
  char *argv[] = {"openssl", "smime", "-sign", "-text", "-in", in, "-out", out, "-signer", ca,
                  "-inkey", cakey, NULL};
  snprintf(file, sizeof file, "%s.p7s", name);
  return run_openssl(argv) < 0 ? -1 : make_public(o, file);
}

/* open DIR/name for writing (mode 0644: nothing secret); NULL with a message */
static FILE *open_out(const sec_opts *o, const char *name)
{
  char path[SEC_PATH];
  in_dir(o, name, path, sizeof path);
  FILE *f = fopen(path, "w");
  if (!f)
    cli_error(CMD, "%s: %s", path, strerror(errno));
  else
    fchmod(fileno(f), 0644);
  return f;
}

/* close f and report a write error on name; 0 or -1 */
static int close_out(FILE *f, const char *name)
{
  int bad = ferror(f);
  if (fclose(f) != 0 || bad) {
    cli_error(CMD, "writing %s failed", name);
    return -1;
  }
  return 0;
}

/* the <domains> element granting every domain id a service accepts */
static void write_domains(FILE *f, const char *indent)
{
  fprintf(f, "%s<domains><id_range><min>0</min><max>%d</max></id_range></domains>\n", indent,
          SEC_DOMAIN_MAX);
}

/* write DIR/governance.xml; 0 or -1 */
static int write_governance(const sec_opts *o)
{
  FILE *f = open_out(o, "governance.xml");
  if (!f) return -1;
  fprintf(f,
          "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<!-- hexsim DDS Security governance, made by `hexsim security init`: only participants\n"
          "     authenticated by this deployment's CA join; discovery, liveliness, every message\n"
          "     and every sample are encrypted; every topic needs a grant in permissions.xml. -->\n"
          "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
          "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
          "  <domain_access_rules>\n"
          "    <domain_rule>\n");
  write_domains(f, "      ");
  fprintf(f,
          "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
          "      <enable_join_access_control>true</enable_join_access_control>\n"
          "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
          "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
          "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
          "      <topic_access_rules>\n"
          "        <topic_rule>\n"
          "          <topic_expression>*</topic_expression>\n"
          "          <enable_discovery_protection>true</enable_discovery_protection>\n"
          "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
          "          <enable_read_access_control>true</enable_read_access_control>\n"
          "          <enable_write_access_control>true</enable_write_access_control>\n"
          "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
          "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
          "        </topic_rule>\n"
          "      </topic_access_rules>\n"
          "    </domain_rule>\n"
          "  </domain_access_rules>\n"
          "</dds>\n");
  return close_out(f, "governance.xml");
}

/* write one <publish> or <subscribe> block for the topics (skipped if none) */
static void write_topics(FILE *f, const char *what, const char *const *topics)
{
  if (!topics[0]) return;
  fprintf(f, "        <%s>\n          <topics>\n", what);
  for (int i = 0; topics[i]; i++)
    fprintf(f, "            <topic>%s</topic>\n", topics[i]);
  fprintf(f, "          </topics>\n          <partitions><partition>hexsim.*</partition></partitions>\n"
             "        </%s>\n", what);
}

/* format t (UTC) as the permissions' validity time */
static void format_time(time_t t, char *buf, size_t len)
{
  struct tm tm;
  gmtime_r(&t, &tm);
  strftime(buf, len, "%Y-%m-%dT%H:%M:%S", &tm);
}

/* write one identity's <grant> */
static void write_grant(FILE *f, const sec_identity *id, const char *from, const char *to)
{
  fprintf(f,
          "    <grant name=\"hexsim-%s\">\n"
          "      <subject_name>CN=hexsim-%s</subject_name>\n"
          "      <validity><not_before>%s</not_before><not_after>%s</not_after></validity>\n"
          "      <allow_rule>\n",
          id->name, id->name, from, to);
  write_domains(f, "        ");
  write_topics(f, "publish", id->pub);
  write_topics(f, "subscribe", id->sub);
  fprintf(f, "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n");
}

/* write DIR/permissions.xml; 0 or -1 */
static int write_permissions(const sec_opts *o)
{
  char from[32], to[32];
  time_t now = time(NULL);
  FILE *f = open_out(o, "permissions.xml");
  if (!f) return -1;
  format_time(now - 3600, from, sizeof from);
  format_time(now + 3650L * 86400, to, sizeof to);
  fprintf(f,
          "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<!-- hexsim DDS Security permissions, made by `hexsim security init`: each service may\n"
          "     write and read exactly its topics of docs/topics.md, in partitions hexsim.*;\n"
          "     everything else is denied. -->\n"
          "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
          "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
          "  <permissions>\n");
  for (int i = 0; i < N_IDENTITIES; i++)
    write_grant(f, &identities[i], from, to);
  fprintf(f, "  </permissions>\n</dds>\n");
  return close_out(f, "permissions.xml");
}

/* the directory holding Cyclone's security plugins, found next to the libddsc in use; "" if not */
static void plugin_dir(char *buf, size_t len)
{
  static const char *const subdirs[] = {"", "/libddsc0debian"};
  Dl_info info;
  char lib[PATH_MAX], probe[SEC_PATH];
  buf[0] = '\0';
  if (!dladdr((void *)dds_create_participant, &info) || !info.dli_fname ||
      !realpath(info.dli_fname, lib))
    return;
  const char *d = dirname(lib);
  for (size_t i = 0; i < sizeof subdirs / sizeof subdirs[0]; i++) {
    snprintf(probe, sizeof probe, "%s%s/libdds_security_auth.so", d, subdirs[i]);
    if (access(probe, R_OK) == 0) {
      snprintf(buf, len, "%s%s/", d, subdirs[i]);
      return;
    }
  }
}

/* write the <General> and <Discovery> of a service's configuration */
static void write_network(FILE *f, const sec_opts *o)
{
  fprintf(f, "    <General>\n");
  if (o->n_hosts == 0)
    fprintf(f, "      <Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>\n");
  fprintf(f, "      <AllowMulticast>false</AllowMulticast>\n    </General>\n"
             "    <Discovery>\n      <ParticipantIndex>auto</ParticipantIndex>\n"
             "      <MaxAutoParticipantIndex>99</MaxAutoParticipantIndex>\n      <Peers>\n");
  if (o->n_hosts == 0)
    fprintf(f, "        <Peer address=\"127.0.0.1\"/>\n");
  for (int i = 0; i < o->n_hosts; i++)
    fprintf(f, "        <Peer address=\"%s\"/>\n", o->hosts[i]);
  fprintf(f, "      </Peers>\n      <LeaseDuration>2 s</LeaseDuration>\n    </Discovery>\n"
             "    <Sizing>\n      <ReceiveBufferSize>128 KiB</ReceiveBufferSize>\n"
             "      <ReceiveBufferChunkSize>32 KiB</ReceiveBufferChunkSize>\n    </Sizing>\n"
             "    <Internal>\n      <WriterLingerDuration>100 ms</WriterLingerDuration>\n"
             "      <Watermarks>\n        <WhcHigh>2 MB</WhcHigh>\n"
             "        <WhcHighInit>2 MB</WhcHighInit>\n        <WhcAdaptive>false</WhcAdaptive>\n"
             "      </Watermarks>\n    </Internal>\n");
}

/* the Library path of plugin kind ("auth", "ac", "crypto"): the file in plugins, or Cyclone's default name */
static const char *plugin_path(const char *plugins, const char *kind, char *buf, size_t len)
{
  if (plugins[0])
    snprintf(buf, len, "%slibdds_security_%s.so", plugins, kind);
  else
    snprintf(buf, len, "dds_security_%s", kind);
  return buf;
}

/* write the <Security> section of a service's configuration */
static void write_security(FILE *f, const sec_opts *o, const char *name, const char *plugins)
{
  const char *d = o->abs;
  char auth[SEC_PATH], ac[SEC_PATH], crypto[SEC_PATH];
  fprintf(f,
          "    <Security>\n"
          "      <Authentication>\n"
          "        <Library path=\"%s\" initFunction=\"init_authentication\" finalizeFunction=\"finalize_authentication\"/>\n"
          "        <IdentityCA>file:%s/ca.pem</IdentityCA>\n"
          "        <IdentityCertificate>file:%s/%s.pem</IdentityCertificate>\n"
          "        <PrivateKey>file:%s/%s_key.pem</PrivateKey>\n"
          "      </Authentication>\n"
          "      <AccessControl>\n"
          "        <Library path=\"%s\" initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\"/>\n"
          "        <PermissionsCA>file:%s/ca.pem</PermissionsCA>\n"
          "        <Governance>file:%s/governance.p7s</Governance>\n"
          "        <Permissions>file:%s/permissions.p7s</Permissions>\n"
          "      </AccessControl>\n"
          "      <Cryptographic>\n"
          "        <Library path=\"%s\" initFunction=\"init_crypto\" finalizeFunction=\"finalize_crypto\"/>\n"
          "      </Cryptographic>\n"
          "    </Security>\n",
          plugin_path(plugins, "auth", auth, sizeof auth), d, d, name, d, name,
          plugin_path(plugins, "ac", ac, sizeof ac), d, d, d,
          plugin_path(plugins, "crypto", crypto, sizeof crypto));
}

/* write DIR/name.xml, the Cyclone configuration of one service; 0 or -1 */
static int write_config(const sec_opts *o, const char *name, const char *plugins)
{
  char file[64];
  snprintf(file, sizeof file, "%s.xml", name);
  FILE *f = open_out(o, file);
  if (!f) return -1;
  fprintf(f,
          "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<!-- Cyclone DDS configuration of hexsim's %s with DDS Security, made by `hexsim security\n"
          "     init`; otherwise as config/cyclonedds-loopback.xml%s. -->\n"
          "<CycloneDDS xmlns=\"https://cdds.io/config\">\n  <Domain id=\"any\">\n",
          name, o->n_hosts ? " but with the --hosts peers on any interface" : " (loopback only)");
  write_network(f, o);
  write_security(f, o, name, plugins);
  fprintf(f, "  </Domain>\n</CycloneDDS>\n");
  return close_out(f, file);
}

/* 1 if DIR already holds a set (its CA) */
static int set_exists(const sec_opts *o)
{
  char path[SEC_PATH];
  return access(in_dir(o, "ca.pem", path, sizeof path), F_OK) == 0 ||
         access(in_dir(o, "ca_key.pem", path, sizeof path), F_OK) == 0;
}

/* create DIR (0700) if missing and resolve it; 0, or -1 with a message */
static int prepare_dir(sec_opts *o)
{
  if (mkdir(o->dir, 0700) < 0 && errno != EEXIST) {
    cli_error(CMD, "cannot create %s: %s", o->dir, strerror(errno));
    return -1;
  }
  if (!realpath(o->dir, o->abs)) {
    cli_error(CMD, "%s: %s", o->dir, strerror(errno));
    return -1;
  }
  if (set_exists(o) && !o->force) {
    cli_error(CMD, "%s already holds a security set (ca.pem); use --force to replace it", o->dir);
    return -1;
  }
  return 0;
}

/* generate the whole set; 0 or -1 */
static int generate(const sec_opts *o)
{
  char plugins[PATH_MAX];
  plugin_dir(plugins, sizeof plugins);
  if (make_ca(o) < 0) return -1;
  for (int i = 0; i < N_IDENTITIES; i++)
    if (make_identity(o, identities[i].name) < 0) return -1;
  if (write_governance(o) < 0 || smime_sign(o, "governance") < 0) return -1;
  if (write_permissions(o) < 0 || smime_sign(o, "permissions") < 0) return -1;
  for (int i = 0; i < N_IDENTITIES; i++)
    if (write_config(o, identities[i].name, plugins) < 0) return -1;
  return 0;
}

/* `security init DIR`: exit status 0, 1 or 4 (CLI_EXIT_*) */
static int init_main(int argc, char **argv)
{
  sec_opts o;
  memset(&o, 0, sizeof o);
  int rc = parse_init(&o, argc, argv);
  if (rc != 0) {
    usage(rc > 0 ? stdout : stderr);
    return rc > 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
  }
  umask(077);
  if (prepare_dir(&o) < 0) return 1;
  if (generate(&o) < 0) {
    cli_error(CMD, "the set in %s is incomplete", o.abs);
    return 1;
  }
  printf("hexsim security: a DDS Security set for clock, plant, arm, controller, logger and "
         "launcher in %s (run with `hexsim run SCENARIO --secure %s`)\n", o.abs, o.abs);
  return 0;
}

int cli_security_main(int argc, char **argv)
{
  if (argc < 2) {
    usage(stderr);
    return CLI_EXIT_USAGE;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    usage(stdout);
    return 0;
  }
  if (strcmp(argv[1], "init") == 0)
    return init_main(argc - 1, argv + 1);
  cli_error(CMD, "unknown action '%s' (only 'init'; see --help)", argv[1]);
  return CLI_EXIT_USAGE;
}
