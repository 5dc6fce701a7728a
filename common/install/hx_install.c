/* hx_install: where this build's files are (see the header). */
#include "hx_install.h"

#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef HX_BINDIR
#error "HX_BINDIR, HX_LIBEXECDIR and HX_DATADIR must give the install directories"
#endif

int hx_install_exe_dir(char *dir, size_t len)
{
  char self[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0)
    return -1;
  self[n] = '\0';
  char *slash = strrchr(self, '/');
  if (!slash || (size_t)(slash - self) >= len)
    return -1;
  *slash = '\0';
  snprintf(dir, len, "%s", self[0] ? self : "/");
  return 0;
}

/* the prefix of an installed executable in dir: dir less a trailing "/" + rel, or "" */
static void prefix_of(const char *dir, const char *rel, char *prefix, size_t len)
{
  size_t nd = strlen(dir), nr = strlen(rel);
  prefix[0] = '\0';
  if (rel[0] == '/' || nr == 0 || nd <= nr + 1 || strcmp(dir + nd - nr, rel) != 0 ||
      dir[nd - nr - 1] != '/')
    return;
  snprintf(prefix, len, "%.*s", (int)(nd - nr - 1), dir);
}

/* the installed prefix of the running executable (in BINDIR or LIBEXECDIR/hexsim), or "" */
static void install_prefix(const char *dir, char *prefix, size_t len)
{
  prefix_of(dir, HX_BINDIR, prefix, len);
  if (!prefix[0])
    prefix_of(dir, HX_LIBEXECDIR "/hexsim", prefix, len);
}

/* 1 if path is a regular file (executable if want_exec) */
static int usable(const char *path, int want_exec)
{
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode) && access(path, want_exec ? X_OK : R_OK) == 0;
}

/* the first usable of fmt[i] % (place, name); 0 or -1 */
static int first_of(const char *const *places, const char *const *fmts, int n, const char *name,
                    int want_exec, char *path, size_t len)
{
  for (int i = 0; i < n; i++) {
    if (!places[i][0])
      continue;
    snprintf(path, len, fmts[i], places[i], name);
    if (usable(path, want_exec))
      return 0;
  }
  return -1;
}

int hx_install_find_exe(const char *name, char *path, size_t len)
{
  char dir[PATH_MAX], prefix[PATH_MAX];
  if (hx_install_exe_dir(dir, sizeof dir) != 0)
    return -1;
  install_prefix(dir, prefix, sizeof prefix);
  const char *places[] = {prefix, dir, dir};
  const char *fmts[] = {"%s/" HX_LIBEXECDIR "/hexsim/%s", "%s/%s", "%s/services/%s"};
  return first_of(places, fmts, 3, name, 1, path, len);
}

int hx_install_find_data(const char *name, char *path, size_t len)
{
  char dir[PATH_MAX], prefix[PATH_MAX];
  if (hx_install_exe_dir(dir, sizeof dir) != 0)
    return -1;
  install_prefix(dir, prefix, sizeof prefix);
  /* build tree: BUILD/hexsim, BUILD/services/hexsim-x, BUILD/tests/.../x find BUILD/config */
  const char *places[] = {prefix, dir, dir, dir};
  const char *fmts[] = {"%s/" HX_DATADIR "/hexsim/%s", "%s/%s", "%s/../%s", "%s/../../%s"};
  return first_of(places, fmts, 4, name, 0, path, len);
}
