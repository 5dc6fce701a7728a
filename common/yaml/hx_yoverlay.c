/* hx_yoverlay: reading files, merging `base:` chains, laying --set settings over the tree. */
#include "hx_yoverlay.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hx_yparse.h"

/* what a file that is not a regular one is, for a message */
static const char *file_kind(mode_t m)
{
  return S_ISDIR(m) ? "a directory" : S_ISFIFO(m) ? "a FIFO" : S_ISCHR(m) ? "a character device"
         : S_ISBLK(m) ? "a block device" : S_ISSOCK(m) ? "a socket" : "of an unknown kind";
}

/* the rest of fd as a NUL-terminated malloc'd string, expected to be `hint` bytes; NULL with
 * errno set, or NULL with the limit it breaks in why */
static char *read_all(int fd, size_t hint, size_t *len, char *why, size_t whylen)
{
  size_t cap = hint + 2, n = 0;   // room for one byte more than expected: a file that grew
  char *buf = malloc(cap);
  for (;;) {
    if (!buf) {
      errno = ENOMEM;
      return NULL;
    }
    ssize_t r = read(fd, buf + n, cap - 1 - n);
    if (r < 0 && errno == EINTR) {
      continue;
    }
    if (r < 0) {
      int e = errno;
      free(buf);
      errno = e;
      return NULL;
    }
    if (r == 0) {
      break;
    }
    n += (size_t)r;
    if (n > (size_t)HX_YTEXT_MAX) {
      snprintf(why, whylen, "more than the limit of %ld bytes", HX_YTEXT_MAX);
      free(buf);
      return NULL;
    }
    if (n == cap - 1) {
      char *bigger = realloc(buf, 2 * cap);
      if (!bigger) {
        free(buf);
      }
      buf = bigger;
      cap *= 2;
    }
  }
  buf[n] = '\0';
  *len = n;
  return buf;
}

char *hx_yread_text(const char *path, size_t *len, char *why, size_t whylen)
{
  why[0] = '\0';
  // O_NONBLOCK: opening a FIFO must not wait for a writer (fstat then refuses it)
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    return NULL;
  }
  struct stat st;
  char *text = NULL;
  if (fstat(fd, &st) != 0) {
    snprintf(why, whylen, "cannot read: %s", strerror(errno));
  } else if (!S_ISREG(st.st_mode)) {
    snprintf(why, whylen, "not a regular file (%s)", file_kind(st.st_mode));
  } else if (st.st_size > HX_YTEXT_MAX) {
    snprintf(why, whylen, "%lld bytes, more than the limit of %ld bytes", (long long)st.st_size,
             HX_YTEXT_MAX);
  } else {
    text = read_all(fd, (size_t)st.st_size, len, why, whylen);
  }
  int e = errno;
  close(fd);
  errno = e;
  return text;
}

/* "cannot read: ..." at the file, or what limit it breaks, for a file that read_file refused */
static int file_error(hx_yld *ld, const char *path, const char *why)
{
  const char *os = strerror(errno);
  int src = hx_yld_add_src(ld, path);
  if (why[0]) {
    return hx_yerr_at(ld, src, 0, "(file)", "%s", why);
  }
  return hx_yerr_at(ld, src, 0, "(file)", "cannot read: %s", os);
}

/* the chain of files being loaded, to detect base cycles */
typedef struct {
  int n;                            /* files on the chain */
  const char *name[HX_YBASE_DEPTH + 1];  /* each as named */
  char *real[HX_YBASE_DEPTH + 1];    /* each canonical (realpath), malloc'd */
} hx_chain;

/* a path named in `file`, relative to its directory */
char *hx_ypath_beside(hx_yld *ld, const char *file, const char *base)
{
  const char *slash = strrchr(file, '/');
  if (base[0] == '/' || !slash) {
    return hx_ystrndup(ld, base, strlen(base));
  }
  size_t dir = (size_t)(slash - file) + 1, blen = strlen(base);
  char *p = hx_yalloc(ld, dir + blen + 1);
  if (p) {
    memcpy(p, file, dir);
    memcpy(p + dir, base, blen);
  }
  return p;
}

/* "a -> b -> a" for a cycle message */
static void chain_text(const hx_chain *ch, int from, const char *last, char *buf, size_t len)
{
  size_t used = 0;
  buf[0] = '\0';
  for (int i = from; i < ch->n && used < len; i++) {
    int w = snprintf(buf + used, len - used, "%s -> ", ch->name[i]);
    used += w > 0 ? (size_t)w : 0;
  }
  if (used < len) {
    snprintf(buf + used, len - used, "%s", last);
  }
}

static hx_ynode *load_chain(hx_yld *ld, const char *path, hx_chain *ch, int from_src, int from_line);

/* the tree of the file a root's `base:` names, with the root laid over it */
static hx_ynode *load_base(hx_yld *ld, const char *path, hx_ynode *root, hx_chain *ch)
{
  int i = hx_ymap_find(root, "base");
  hx_ynode *b = root->item[i];
  int bline = root->key_line[i];
  if (b->kind != HX_YSCALAR || !b->text[0]) {
    return hx_yerr_at(ld, b->src, b->line, "base", "expected a file name"), NULL;
  }
  if (ch->n > HX_YBASE_DEPTH) {
    return hx_yerr_at(ld, b->src, bline, "base", "more than %d nested bases", HX_YBASE_DEPTH), NULL;
  }
  char *bpath = hx_ypath_beside(ld, path, b->text);
  hx_ynode *under = bpath ? load_chain(ld, bpath, ch, b->src, b->line) : NULL;
  if (!under) {
    return NULL;
  }
  hx_ymap_remove(root, "base");
  return hx_ytree_merge(ld, under, root) < 0 ? NULL : under;
}

/* a file's text as a tree whose root is a mapping, its source named `path`; NULL with a message */
static hx_ynode *file_tree(hx_yld *ld, const char *path, const char *text, size_t len)
{
  int src = hx_yld_add_src(ld, path);
  int empty = 0;
  hx_ynode *root = src >= 0 ? hx_yparse(ld, text, len, src, 0, "(syntax)", &empty) : NULL;
  if (!root && empty) {
    hx_yerr_at(ld, src, 1, "(root)", "expected a mapping, got an empty document");
  } else if (root && root->kind != HX_YMAP) {
    hx_yerr_at(ld, root->src, root->line, "(root)", "expected a mapping");
    root = NULL;
  }
  return root;
}

/* file -> tree with its bases merged under it; errors in reading a base are reported at `base:` */
static hx_ynode *load_chain(hx_yld *ld, const char *path, hx_chain *ch, int from_src, int from_line)
{
  size_t len = 0;
  char why[HX_YMSG_MAX / 2];
  char *text = hx_yread_text(path, &len, why, sizeof(why));
  if (!text && from_src < 0) {
    return file_error(ld, path, why), NULL;
  }
  if (!text) {
    if (why[0]) {
      return hx_yerr_at(ld, from_src, from_line, "base", "'%s': %s", path, why), NULL;
    }
    return hx_yerr_at(ld, from_src, from_line, "base", "cannot read '%s': %s", path, strerror(errno)), NULL;
  }
  char *real = realpath(path, NULL);
  for (int i = 0; real && i < ch->n; i++) {
    if (ch->real[i] && strcmp(ch->real[i], real) == 0) {
      char cyc[HX_YMSG_MAX / 2];
      chain_text(ch, i, path, cyc, sizeof(cyc));
      free(real);
      free(text);
      return hx_yerr_at(ld, from_src, from_line, "base", "cycle of bases: %s", cyc), NULL;
    }
  }
  ch->name[ch->n] = path;
  ch->real[ch->n] = real;
  ch->n++;
  hx_ynode *root = file_tree(ld, path, text, len);
  free(text);
  if (root && hx_ymap_find(root, "base") >= 0) {
    root = load_base(ld, path, root, ch);
  }
  ch->n--;
  free(ch->real[ch->n]);
  return root;
}

/* lay a value at the place a --set key names (creating absent keys); `where` names it in messages */
static int set_place(hx_yld *ld, hx_ynode *root, const hx_ykey_seg *seg, int nseg, hx_ynode *val,
                     const char *where, int src, int line)
{
  hx_ynode *cur = root;
  for (int s = 0; s < nseg; s++) {
    hx_ynode **slot;
    int *kline = NULL;
    if (seg[s].is_index) {
      if (cur->kind != HX_YSEQ) {
        return hx_yerr_at(ld, src, line, where, "cannot index: not a sequence");
      }
      if (seg[s].index >= cur->n) {
        return hx_yerr_at(ld, src, line, where, "index %d out of range (%d items)", seg[s].index, cur->n);
      }
      slot = &cur->item[seg[s].index];
    } else {
      if (cur->kind != HX_YMAP) {
        return hx_yerr_at(ld, src, line, where, "cannot set '%s': its parent is not a mapping", seg[s].name);
      }
      int i = hx_ymap_find(cur, seg[s].name);
      if (i < 0) {
        if (s + 1 < nseg && seg[s + 1].is_index) {
          return hx_yerr_at(ld, src, line, where, "cannot index '%s': no such key", seg[s].name);
        }
        // an absent key is added, with empty mappings on the way, so optional groups can be set
        hx_ynode *child = s == nseg - 1 ? val : hx_ynode_new(ld, HX_YMAP, src, line);
        char *k = hx_ystrndup(ld, seg[s].name, strlen(seg[s].name));
        if (!child || !k || hx_ynode_append(ld, cur, k, line, child) < 0) {
          return -1;
        }
        i = cur->n - 1;
      }
      slot = &cur->item[i];
      kline = &cur->key_line[i];
    }
    if (s < nseg - 1) {
      cur = *slot;
      continue;
    }
    if (*slot != val) {
      // a mapping laid over a mapping hx_ymerges, as a file over its base does; anything else replaces
      if (hx_ymerges(*slot, val)) {
        if (hx_ytree_merge(ld, *slot, val) < 0) {
          return -1;
        }
      } else {
        *slot = val;
      }
    }
    if (kline) {
      *kline = line;
    }
  }
  return 0;
}

/* lay one KEY=VALUE setting (number k, 1-based) over the tree; its source is "--set", its line k */
static int set_apply(hx_yld *ld, hx_ynode *root, const char *set, int k)
{
  int src = hx_yld_add_src(ld, HX_YSET_SOURCE);
  if (src < 0) {
    return -1;
  }
  const char *eq = set ? strchr(set, '=') : NULL;
  if (!set) {
    return hx_yerr_at(ld, src, k, "(key)", "expected KEY=VALUE (got nothing)");
  }
  if (!eq) {
    return hx_yerr_at(ld, src, k, set, "expected KEY=VALUE (no '=')");
  }
  char where[HX_YKEY_MAX];
  snprintf(where, sizeof(where), "%.*s", (int)(eq - set), set);
  hx_ykey_seg seg[HX_YKEY_SEGS];
  int nseg = hx_ykey_split(set, (size_t)(eq - set), seg, HX_YKEY_SEGS);
  if (nseg <= 0) {
    return hx_yerr_at(ld, src, k, where[0] ? where : "(empty)",
                      "malformed key: expected names joined by '.', each optionally followed by [index]");
  }
  int empty = 0;
  hx_ynode *val = hx_yparse(ld, eq + 1, strlen(eq + 1), src, k, where, &empty);
  if (!val && empty) {
    // "key=" is an empty (null) scalar, as "key:" is in a file
    if ((val = hx_ynode_new(ld, HX_YSCALAR, src, k))) {
      val->plain = 1;
      val->text = hx_ystrndup(ld, "", 0);
    }
  }
  if (!val || (val->kind == HX_YSCALAR && !val->text)) {
    return -1;
  }
  return set_place(ld, root, seg, nseg, val, where, src, k);
}

/* file + bases + settings -> one merged tree, or NULL with a message */
hx_ynode *hx_yload_tree(hx_yld *ld, const char *path, const char *const *sets, int nsets)
{
  hx_chain ch;
  memset(&ch, 0, sizeof(ch));
  hx_ynode *root = load_chain(ld, path, &ch, -1, 0);
  for (int k = 0; root && k < nsets; k++) {
    if (set_apply(ld, root, sets[k], k + 1) < 0) {
      root = NULL;
    }
  }
  return root;
}

/* one file (no bases, no settings) -> a tree whose root is a mapping */
hx_ynode *hx_yload_file(hx_yld *ld, const char *path)
{
  size_t len = 0;
  char why[HX_YMSG_MAX / 2];
  char *text = hx_yread_text(path, &len, why, sizeof(why));
  if (!text) {
    return file_error(ld, path, why), NULL;
  }
  hx_ynode *root = file_tree(ld, path, text, len);
  free(text);
  return root;
}
