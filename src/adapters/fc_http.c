/* fc_http.c: libmicrohttpd behind fc_http.h. */
#define _GNU_SOURCE /* POLLRDHUP: a client that closed its side */
#include "fc_http.h"

#include "fc_io.h"
#include "fc_json.h"

#include <arpa/inet.h>
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <malloc.h>
#include <time.h>
#include <sys/time.h>

#include <dlfcn.h>
#include <microhttpd.h>
#include <nettle/base64.h>
#include <nettle/sha1.h>

/* libmicrohttpd is opened when a server starts, not when fingercap does: linked, it brings GnuTLS,
   whose start-up cost every command about 10 ms (the explorer is the one command that serves).
   Its calls go through these pointers, named as the library names them. */
#ifndef FC_MHD_SONAME
#define FC_MHD_SONAME "libmicrohttpd.so.12"
#endif
static struct {
  struct MHD_Daemon *(*start_daemon)(unsigned int, uint16_t, MHD_AcceptPolicyCallback, void *,
                                     MHD_AccessHandlerCallback, void *, ...);
  void (*stop_daemon)(struct MHD_Daemon *);
  const union MHD_DaemonInfo *(*get_daemon_info)(struct MHD_Daemon *, enum MHD_DaemonInfoType, ...);
  const char *(*lookup_connection_value)(struct MHD_Connection *, enum MHD_ValueKind, const char *);
  int (*get_connection_values)(struct MHD_Connection *, enum MHD_ValueKind, MHD_KeyValueIterator, void *);
  const union MHD_ConnectionInfo *(*get_connection_info)(struct MHD_Connection *, enum MHD_ConnectionInfoType, ...);
  struct MHD_Response *(*create_response_from_buffer)(size_t, void *, enum MHD_ResponseMemoryMode);
  struct MHD_Response *(*create_response_for_upgrade)(MHD_UpgradeHandler, void *);
  enum MHD_Result (*add_response_header)(struct MHD_Response *, const char *, const char *);
  enum MHD_Result (*queue_response)(struct MHD_Connection *, unsigned int, struct MHD_Response *);
  void (*destroy_response)(struct MHD_Response *);
  enum MHD_Result (*upgrade_action)(struct MHD_UpgradeResponseHandle *, enum MHD_UpgradeAction, ...);
} mhd;
static pthread_once_t mhd_once = PTHREAD_ONCE_INIT;
static char mhd_err[300];

static void mhd_open(void) {
  void *h = dlopen(FC_MHD_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (!h) h = dlopen("libmicrohttpd.so", RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    snprintf(mhd_err, sizeof mhd_err, "cannot load libmicrohttpd (%s): install libmicrohttpd12", dlerror());
    return;
  }
  struct {
    void **fn;
    const char *name;
  } sym[] = {{(void **)&mhd.start_daemon, "MHD_start_daemon"},
             {(void **)&mhd.stop_daemon, "MHD_stop_daemon"},
             {(void **)&mhd.get_daemon_info, "MHD_get_daemon_info"},
             {(void **)&mhd.lookup_connection_value, "MHD_lookup_connection_value"},
             {(void **)&mhd.get_connection_values, "MHD_get_connection_values"},
             {(void **)&mhd.get_connection_info, "MHD_get_connection_info"},
             {(void **)&mhd.create_response_from_buffer, "MHD_create_response_from_buffer"},
             {(void **)&mhd.create_response_for_upgrade, "MHD_create_response_for_upgrade"},
             {(void **)&mhd.add_response_header, "MHD_add_response_header"},
             {(void **)&mhd.queue_response, "MHD_queue_response"},
             {(void **)&mhd.destroy_response, "MHD_destroy_response"},
             {(void **)&mhd.upgrade_action, "MHD_upgrade_action"}};
  for (size_t i = 0; i < sizeof sym / sizeof *sym; i++)
    if (!(*sym[i].fn = dlsym(h, sym[i].name))) {
      snprintf(mhd_err, sizeof mhd_err, "libmicrohttpd has no %s", sym[i].name);
      mhd.start_daemon = NULL;
      return;
    }
}
#define MHD_start_daemon mhd.start_daemon
#define MHD_stop_daemon mhd.stop_daemon
#define MHD_get_daemon_info mhd.get_daemon_info
#define MHD_lookup_connection_value mhd.lookup_connection_value
#define MHD_get_connection_values mhd.get_connection_values
#define MHD_get_connection_info mhd.get_connection_info
#define MHD_create_response_from_buffer mhd.create_response_from_buffer
#define MHD_create_response_for_upgrade mhd.create_response_for_upgrade
#define MHD_add_response_header mhd.add_response_header
#define MHD_queue_response mhd.queue_response
#define MHD_destroy_response mhd.destroy_response
#define MHD_upgrade_action mhd.upgrade_action

#define WS_MAXSESS 64    /* slots for sessions */
#define WS_SESSIONS 32   /* sessions open at once: well below the connections one address may hold */
#define CONNECTIONS 512u /* the daemon's connection limit, and one address's */
#define PER_IP 384u
#define IDLE_S 15u      /* a connection that sends nothing for this long is closed */
#define WS_IDLE_S 600.0 /* a session that sends nothing for this long is closed (1001) */

struct fc_http {
  struct MHD_Daemon *d;
  fc_http_handler h;
  void *cls;
  /* the WebSocket sessions: each on its own thread, counted so that stopping waits for them */
  pthread_mutex_t mu;
  pthread_cond_t gone;
  int nws, stopping;
  MHD_socket ws_sock[WS_MAXSESS];
  double ws_idle; /* seconds */
};

/* has the client of socket fd gone (closed its side, or the connection broken)? */
static int client_gone(void *arg) {
  struct pollfd p = {(int)(intptr_t)arg, POLLRDHUP, 0};
  return poll(&p, 1, 0) > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL));
}

/* the handler (its work cancelled if the client of socket fd, when fd >= 0, goes away meanwhile:
   fc_cancel_requested), and afterwards, when the call was long (a large coupling or reach), the
   heap's free pages given back to the system, so that the server's memory returns near its
   baseline */
static void call(fc_http_handler h, void *cls, int fd, const char *method, const char *path, int n,
                 const char *const *k, const char *const *v, fc_http_reply *r) {
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  if (fd >= 0) fc_cancel_set(client_gone, (void *)(intptr_t)fd);
  h(cls, method, path, n, k, v, r);
  fc_cancel_set(NULL, NULL);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  if ((double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec) > 0.02) malloc_trim(0);
}

typedef struct {
  int n, over;
  const char *k[FC_HTTP_MAXARGS], *v[FC_HTTP_MAXARGS];
} args;

static enum MHD_Result collect(void *cls, enum MHD_ValueKind kind, const char *key, const char *value) {
  (void)kind;
  args *a = cls;
  if (a->n == FC_HTTP_MAXARGS) {
    a->over = 1;
    return MHD_NO;
  }
  a->k[a->n] = key ? key : "";
  a->v[a->n] = value ? value : "";
  a->n++;
  return MHD_YES;
}

static enum MHD_Result send_reply(struct MHD_Connection *c, fc_http_reply *r);

/* the one refusal of a request with more query arguments than FC_HTTP_MAXARGS */
static void too_many_args(fc_http_reply *r) {
  char m[96];
  snprintf(m, sizeof m, "too many query arguments (at most %d)", FC_HTTP_MAXARGS);
  fc_http_error(r, 400, m);
}

/* ---------------------------------------------------------------- query strings */

static int hexval(int c) {
  return c >= '0' && c <= '9'   ? c - '0'
         : c >= 'a' && c <= 'f' ? c - 'a' + 10
         : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                : -1;
}

/* percent-decoding in place ("+" is a space, as in a form's query); a "%" not followed by two
   hexadecimal digits stays as it is (as libmicrohttpd leaves it) */
static void url_decode(char *s) {
  char *o = s;
  for (; *s; s++) {
    if (*s == '+') *o++ = ' ';
    else if (*s == '%' && hexval((unsigned char)s[1]) >= 0 && hexval((unsigned char)s[2]) >= 0) {
      *o++ = (char)(hexval((unsigned char)s[1]) * 16 + hexval((unsigned char)s[2]));
      s += 2;
    } else *o++ = *s;
  }
  *o = 0;
}

int fc_http_split_query(char *q, const char **keys, const char **vals, int max) {
  int n = 0;
  while (q && *q) {
    char *amp = strchr(q, '&');
    if (amp) *amp = 0;
    if (*q) {
      if (n == max) return -1;
      char *eq = strchr(q, '=');
      if (eq) *eq++ = 0;
      url_decode(q);
      if (eq) url_decode(eq);
      keys[n] = q;
      vals[n] = eq ? eq : "";
      n++;
    }
    q = amp ? amp + 1 : NULL;
  }
  return n;
}

/* ---------------------------------------------------------------- WebSocket (RFC 6455) */

long fc_ws_frame(unsigned char *buf, size_t n, size_t max, fc_ws_frame_info *f) {
  memset(f, 0, sizeof *f);
  if (n < 2) return 0;
  const int b0 = buf[0], b1 = buf[1];
  f->fin = b0 >> 7;
  f->op = b0 & 15;
  if (b0 & 0x70) {
    f->why = "reserved bits set (no extension was agreed)";
    return -1;
  }
  if (!(b1 & 0x80)) {
    f->why = "a client's frame must be masked";
    return -1;
  }
  if (f->op != 0 && f->op != 1 && f->op != 2 && f->op != 8 && f->op != 9 && f->op != 10) {
    f->why = "unknown opcode";
    return -1;
  }
  size_t h = 2;
  uint64_t len = b1 & 127;
  if (len == 126) {
    if (n < 4) return 0;
    len = (uint64_t)buf[2] << 8 | buf[3];
    h = 4;
  } else if (len == 127) {
    if (n < 10) return 0;
    len = 0;
    for (int i = 0; i < 8; i++) len = len << 8 | buf[2 + i];
    h = 10;
  }
  if (f->op >= 8 && (!f->fin || len > 125)) {
    f->why = "a control frame must be whole and at most 125 bytes";
    return -1;
  }
  if (len > max) {
    f->why = "message too large";
    f->too_large = 1;
    return -1;
  }
  if (n < h + 4) return 0;
  const unsigned char *mask = buf + h;
  h += 4;
  if (n - h < len) return 0;
  f->payload = buf + h;
  f->len = (size_t)len;
  for (size_t i = 0; i < f->len; i++) f->payload[i] ^= mask[i & 3];
  return (long)(h + len);
}

int fc_ws_accept_key(const char *key, char out[29]) {
  static const char guid[] = "258EAFA5-E914-47DA-95CA-C5AB0DC85B11";
  size_t kl = key ? strlen(key) : 0;
  if (kl != 24) return -1; /* the base64 of 16 bytes */
  struct sha1_ctx c;
  uint8_t d[SHA1_DIGEST_SIZE];
  sha1_init(&c);
  sha1_update(&c, kl, (const uint8_t *)key);
  sha1_update(&c, sizeof guid - 1, (const uint8_t *)guid);
  sha1_digest(&c, sizeof d, d);
  base64_encode_raw(out, sizeof d, d);
  out[BASE64_ENCODE_RAW_LENGTH(SHA1_DIGEST_SIZE)] = 0;
  return 0;
}

static int send_all(MHD_socket sock, const void *buf, size_t len) {
  const char *p = buf;
  while (len) {
    ssize_t k = send(sock, p, len, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return -1;
    p += k;
    len -= (size_t)k;
  }
  return 0;
}

static int ws_send(MHD_socket sock, int op, const void *data, size_t len) {
  unsigned char h[10];
  size_t hl = 2;
  h[0] = (unsigned char)(0x80 | op);
  if (len < 126) h[1] = (unsigned char)len;
  else if (len < 65536) {
    h[1] = 126;
    h[2] = (unsigned char)(len >> 8);
    h[3] = (unsigned char)len;
    hl = 4;
  } else {
    h[1] = 127;
    for (int i = 0; i < 8; i++) h[2 + i] = (unsigned char)((uint64_t)len >> (56 - 8 * i));
    hl = 10;
  }
  /* header and payload in one segment: two sends would wait on Nagle and the peer's delayed ACK */
  struct iovec iov[2] = {{h, hl}, {(void *)data, len}};
  struct msghdr mh;
  memset(&mh, 0, sizeof mh);
  mh.msg_iov = iov;
  mh.msg_iovlen = len ? 2 : 1;
  ssize_t k;
  while ((k = sendmsg(sock, &mh, MSG_NOSIGNAL)) < 0 && errno == EINTR) {}
  if (k < 0) return -1;
  size_t sent = (size_t)k;
  if (sent < hl) return send_all(sock, h + sent, hl - sent) || (len && send_all(sock, data, len)) ? -1 : 0;
  sent -= hl;
  return sent < len ? send_all(sock, (const char *)data + sent, len - sent) : 0;
}

static void ws_close(MHD_socket sock, int code, const char *why) {
  unsigned char b[125];
  size_t n = strlen(why);
  if (n > 120) n = 120;
  b[0] = (unsigned char)(code >> 8);
  b[1] = (unsigned char)code;
  memcpy(b + 2, why, n);
  ws_send(sock, 8, b, n + 2);
}

static void ws_call_fd(fc_http_handler h, void *cls, int fd, char *msg, char **reply, size_t *rlen);
void fc_ws_call(fc_http_handler h, void *cls, char *msg, char **reply, size_t *rlen) {
  ws_call_fd(h, cls, -1, msg, reply, rlen);
}

static void ws_call_fd(fc_http_handler h, void *cls, int fd, char *msg, char **reply, size_t *rlen) {
  /* "ID PATH[?QUERY]": the reply "ID STATUS BODY" */
  char *sp = strchr(msg, ' ');
  size_t il = sp ? (size_t)(sp - msg) : 0;
  int idok = il > 0 && il <= 15;
  for (size_t i = 0; idok && i < il; i++) idok = isdigit((unsigned char)msg[i]);
  fc_http_reply r = {0, NULL, NULL, 0, NULL};
  const char *id = "0";
  if (!idok) fc_http_error(&r, 400, "a message is \"ID /api/CALL?QUERY\" (ID: up to 15 digits)");
  else {
    *sp = 0;
    id = msg;
    char *path = sp + 1, *q = strchr(path, '?');
    if (q) *q++ = 0;
    const char *k[FC_HTTP_MAXARGS], *v[FC_HTTP_MAXARGS];
    int n = fc_http_split_query(q, k, v, FC_HTTP_MAXARGS);
    if (strncmp(path, "/api/", 5)) fc_http_error(&r, 400, "only the /api/ calls are answered over the socket");
    else if (n < 0) too_many_args(&r);
    else call(h, cls, fd, "GET", path, n, k, v, &r);
  }
  char head[48];
  int hl = snprintf(head, sizeof head, "%s %d ", id, r.status);
  *rlen = (size_t)hl + r.len;
  *reply = malloc(*rlen + 1);
  if (*reply) {
    memcpy(*reply, head, (size_t)hl);
    if (r.len) memcpy(*reply + hl, r.body, r.len);
    (*reply)[*rlen] = 0;
  } else *rlen = 0;
  free(r.body);
}

typedef struct {
  fc_http *s;
  struct MHD_UpgradeResponseHandle *urh;
  MHD_socket sock;
  unsigned char *buf; /* what has been read and not yet taken as frames */
  size_t n, cap;
  int slot;
} ws_sess;

static void *ws_run(void *u) {
  ws_sess *w = u;
  const size_t max = FC_WS_MAXMSG;
  char *msg = malloc(max + 1); /* the message being assembled from its fragments */
  size_t mlen = 0;
  int in_msg = 0, ok = msg != NULL;
  int fl = fcntl(w->sock, F_GETFL), one = 1;
  if (fl != -1) fcntl(w->sock, F_SETFL, fl & ~O_NONBLOCK);
  setsockopt(w->sock, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  struct timeval idle = {(time_t)w->s->ws_idle, (suseconds_t)((w->s->ws_idle - (double)(time_t)w->s->ws_idle) * 1e6)};
  setsockopt(w->sock, SOL_SOCKET, SO_RCVTIMEO, &idle, sizeof idle);
  while (ok) {
    fc_ws_frame_info f;
    long used = fc_ws_frame(w->buf, w->n, max, &f);
    if (used < 0) {
      ws_close(w->sock, f.too_large ? 1009 : 1002, f.why);
      break;
    }
    if (used == 0) { /* more bytes */
      if (w->n == w->cap) {
        size_t cap = w->cap * 2;
        unsigned char *b = realloc(w->buf, cap);
        if (!b) break;
        w->buf = b;
        w->cap = cap;
      }
      ssize_t k = recv(w->sock, w->buf + w->n, w->cap - w->n, 0);
      if (k < 0 && errno == EINTR) continue;
      if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) { /* idle: the slot back for another tab */
        ws_close(w->sock, 1001, "idle for too long");
        break;
      }
      if (k <= 0) break;
      w->n += (size_t)k;
      continue;
    }
    if (f.op == 8) {
      ws_send(w->sock, 8, f.payload, f.len >= 2 ? 2 : 0);
      break;
    }
    if (f.op == 9) ok = ws_send(w->sock, 10, f.payload, f.len) == 0;
    else if (f.op == 1 || f.op == 2 || f.op == 0) {
      if ((f.op == 0) != in_msg) {
        ws_close(w->sock, 1002, f.op ? "a new message inside a fragmented one" : "a continuation without a message");
        break;
      }
      if (f.op == 2) {
        ws_close(w->sock, 1003, "text messages only");
        break;
      }
      if (mlen + f.len > max) {
        ws_close(w->sock, 1009, "message too large");
        break;
      }
      memcpy(msg + mlen, f.payload, f.len);
      mlen += f.len;
      in_msg = !f.fin;
      if (f.fin) {
        msg[mlen] = 0;
        char *rep;
        size_t rl;
        if (memchr(msg, 0, mlen)) {
          ws_close(w->sock, 1007, "a NUL byte in a text message");
          break;
        }
        ws_call_fd(w->s->h, w->s->cls, (int)w->sock, msg, &rep, &rl);
        ok = rep && ws_send(w->sock, 1, rep, rl) == 0;
        free(rep);
        mlen = 0;
      }
    }
    memmove(w->buf, w->buf + used, w->n - (size_t)used);
    w->n -= (size_t)used;
  }
  free(msg);
  MHD_upgrade_action(w->urh, MHD_UPGRADE_ACTION_CLOSE);
  fc_http *s = w->s;
  pthread_mutex_lock(&s->mu);
  s->ws_sock[w->slot] = MHD_INVALID_SOCKET;
  s->nws--;
  pthread_cond_broadcast(&s->gone);
  pthread_mutex_unlock(&s->mu);
  free(w->buf);
  free(w);
  return NULL;
}

static void on_upgraded(void *cls, struct MHD_Connection *c, void *con_cls, const char *extra, size_t nextra,
                        MHD_socket sock, struct MHD_UpgradeResponseHandle *urh) {
  (void)c;
  (void)con_cls;
  fc_http *s = cls;
  ws_sess *w = calloc(1, sizeof *w);
  size_t cap = 4096;
  while (cap < nextra) cap *= 2;
  if (w) w->buf = malloc(cap);
  pthread_mutex_lock(&s->mu);
  int slot = -1;
  for (int i = 0; i < WS_MAXSESS && !s->stopping; i++)
    if (s->ws_sock[i] == MHD_INVALID_SOCKET) {
      slot = i;
      break;
    }
  pthread_t th;
  if (!w || !w->buf || slot < 0) goto refuse;
  w->s = s;
  w->urh = urh;
  w->sock = sock;
  w->cap = cap;
  w->n = nextra;
  w->slot = slot;
  if (nextra) memcpy(w->buf, extra, nextra);
  s->ws_sock[slot] = sock;
  s->nws++;
  /* the session's thread takes no signals (it inherits the mask): they go to the program's own
     threads, as if the library had none */
  sigset_t all, old;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &old);
  int bad = pthread_create(&th, NULL, ws_run, w);
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  if (bad) {
    s->ws_sock[slot] = MHD_INVALID_SOCKET;
    s->nws--;
    goto refuse;
  }
  pthread_detach(th);
  pthread_mutex_unlock(&s->mu);
  return;
refuse:
  pthread_mutex_unlock(&s->mu);
  if (w) free(w->buf);
  free(w);
  MHD_upgrade_action(urh, MHD_UPGRADE_ACTION_CLOSE);
}

/* GET /api/ws with the WebSocket handshake's headers: 101 and the session, or the reason why not */
/* a request for this server by a name that cannot be another site's: localhost or an IP address,
   with this server's port (a DNS name that resolves here, as a rebinding page's does, is refused) */
static int host_ok(const fc_http *s, const char *host) {
  if (!host) return 0;
  const char *colon = strrchr(host, ':');
  const int port = fc_http_port(s);
  char name[128];
  size_t n = colon ? (size_t)(colon - host) : strlen(host);
  if (n == 0 || n >= sizeof name) return 0;
  if (colon) {
    char *e;
    long p = strtol(colon + 1, &e, 10);
    if (e == colon + 1 || *e || p != port) return 0;
  } else if (port != 80) return 0;
  memcpy(name, host, n);
  name[n] = 0;
  if (name[0] == '[' && name[n - 1] == ']') { /* [::1] */
    memmove(name, name + 1, n - 2);
    name[n - 2] = 0;
  }
  unsigned char a[16];
  return !strcmp(name, "localhost") || inet_pton(AF_INET, name, a) == 1 || inet_pton(AF_INET6, name, a) == 1;
}

/* a request a page made: from this server's own page only (a request without Origin, or one a user
   typed, is not a page's) */
static const char *foreign(const fc_http *s, struct MHD_Connection *c) {
  const char *host = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Host");
  if (!host_ok(s, host))
    return "the explorer answers requests for localhost or this machine's address only (Host names another site)";
  const char *origin = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Origin");
  if (origin && (strncmp(origin, "http://", 7) || !host_ok(s, origin + 7)))
    return "a request from another origin is refused (only the page this server serves may call it)";
  const char *site = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Sec-Fetch-Site");
  if (site && strcmp(site, "same-origin") && strcmp(site, "none"))
    return "a request from another site is refused (only the page this server serves may call it)";
  return NULL;
}

static enum MHD_Result upgrade(fc_http *s, struct MHD_Connection *c, const char *url) {
  fc_http_reply r = {0, NULL, NULL, 0, NULL};
  const char *ver = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Sec-WebSocket-Version");
  const char *key = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Sec-WebSocket-Key");
  const char *origin = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Origin");
  const char *host = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Host");
  char accept[29], want[300];
  snprintf(want, sizeof want, "http://%.280s", host ? host : "");
  pthread_mutex_lock(&s->mu);
  const int full = s->nws >= WS_SESSIONS;
  pthread_mutex_unlock(&s->mu);
  if (strcmp(url, "/api/ws")) fc_http_error(&r, 404, "the WebSocket is at /api/ws");
  else if (full) fc_http_error(&r, 503, "too many WebSocket sessions open (32): the page falls back to plain requests");
  else if (origin && strcmp(origin, want))
    fc_http_error(&r, 403,
                  "a WebSocket from another origin is refused (only the page this server serves may open one)");
  else if (!ver || strcmp(ver, "13")) fc_http_error(&r, 426, "WebSocket version 13 expected (Sec-WebSocket-Version)");
  else if (fc_ws_accept_key(key, accept)) fc_http_error(&r, 400, "Sec-WebSocket-Key: expected the base64 of 16 bytes");
  else {
    struct MHD_Response *resp = MHD_create_response_for_upgrade(on_upgraded, s);
    if (!resp) return MHD_NO;
    MHD_add_response_header(resp, MHD_HTTP_HEADER_UPGRADE, "websocket");
    MHD_add_response_header(resp, "Sec-WebSocket-Accept", accept);
    enum MHD_Result ret = MHD_queue_response(c, MHD_HTTP_SWITCHING_PROTOCOLS, resp);
    MHD_destroy_response(resp);
    return ret;
  }
  return send_reply(c, &r);
}

static enum MHD_Result send_reply(struct MHD_Connection *c, fc_http_reply *r) {
  struct MHD_Response *resp = MHD_create_response_from_buffer(r->len, r->body ? r->body : (void *)"",
                                                              r->body ? MHD_RESPMEM_MUST_FREE : MHD_RESPMEM_PERSISTENT);
  if (!resp) {
    free(r->body);
    return MHD_NO;
  }
  MHD_add_response_header(resp, "Content-Type", r->ctype ? r->ctype : "text/plain; charset=utf-8");
  MHD_add_response_header(resp, "Cache-Control", r->cache ? r->cache : "no-store");
  MHD_add_response_header(resp, "X-Content-Type-Options", "nosniff");
  enum MHD_Result ret = MHD_queue_response(c, (unsigned)r->status, resp);
  MHD_destroy_response(resp);
  return ret;
}

static enum MHD_Result on_request(void *cls, struct MHD_Connection *c, const char *url, const char *method,
                                  const char *version, const char *upload, size_t *upload_size, void **state) {
  (void)version;
  (void)upload;
  fc_http *s = cls;
  static int first;
  if (*state == NULL) {
    *state = &first;
    return MHD_YES;
  } /* headers seen; wait for the body */
  fc_http_reply r = {0, NULL, NULL, 0, NULL};
  if (*upload_size) { /* a body: never expected (every call is a GET) */
    *upload_size = 0;
    return MHD_YES;
  }
  if (strcmp(method, "GET") && strcmp(method, "HEAD")) {
    fc_http_error(&r, 405, "only GET requests are served");
    return send_reply(c, &r);
  }
  const char *why = foreign(s, c);
  if (why) {
    fc_http_error(&r, 403, why);
    return send_reply(c, &r);
  }
  const char *up = MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_UPGRADE);
  if (up && !strcasecmp(up, "websocket")) return upgrade(s, c, url);
  args a;
  a.n = 0;
  a.over = 0;
  MHD_get_connection_values(c, MHD_GET_ARGUMENT_KIND, collect, &a);
  if (a.over) {
    too_many_args(&r);
    return send_reply(c, &r);
  }
  const union MHD_ConnectionInfo *ci = MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
  call(s->h, s->cls, ci ? (int)ci->connect_fd : -1, method, url, a.n, a.k, a.v, &r);
  return send_reply(c, &r);
}

/* every connection without Nagle's delay: a reply is small and wanted at once */
static void on_connection(void *cls, struct MHD_Connection *c, void **socket_context,
                          enum MHD_ConnectionNotificationCode toe) {
  (void)cls;
  (void)socket_context;
  if (toe != MHD_CONNECTION_NOTIFY_STARTED) return;
  const union MHD_ConnectionInfo *ci = MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
  int one = 1;
  if (ci) setsockopt(ci->connect_fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

fc_http *fc_http_start(const char *addr, int port, fc_http_handler h, void *cls, char *err, size_t errsz) {
  pthread_once(&mhd_once, mhd_open);
  if (!mhd.start_daemon) {
    snprintf(err, errsz, "%s", mhd_err);
    return NULL;
  }
  struct sockaddr_in sa;
  memset(&sa, 0, sizeof sa);
  sa.sin_family = AF_INET;
  sa.sin_port = htons((uint16_t)port);
  if (inet_pton(AF_INET, addr, &sa.sin_addr) != 1) {
    snprintf(err, errsz, "--listen %s: expected an IPv4 address such as 127.0.0.1", addr);
    return NULL;
  }
  fc_http *s = calloc(1, sizeof *s);
  if (!s) {
    snprintf(err, errsz, "out of memory");
    return NULL;
  }
  s->h = h;
  s->cls = cls;
  pthread_mutex_init(&s->mu, NULL);
  pthread_cond_init(&s->gone, NULL);
  for (int i = 0; i < WS_MAXSESS; i++) s->ws_sock[i] = MHD_INVALID_SOCKET;
  s->ws_idle = WS_IDLE_S;
  /* four threads on epoll (thread per connection cost the browser milliseconds a request); a
     request line with its headers in 32 kB; every client is on this machine, so one address may
     hold most of the connections (idle ones, half-open ones, sessions: a few tens cannot lock out
     another tab); idle connections closed after 15 s */
  s->d = MHD_start_daemon(
      MHD_USE_EPOLL_INTERNAL_THREAD | MHD_USE_TURBO | MHD_ALLOW_UPGRADE, (uint16_t)port, NULL, NULL, on_request, s,
      MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&sa, MHD_OPTION_CONNECTION_MEMORY_LIMIT, (size_t)32768,
      MHD_OPTION_THREAD_POOL_SIZE, 4u, MHD_OPTION_CONNECTION_LIMIT, CONNECTIONS, MHD_OPTION_PER_IP_CONNECTION_LIMIT,
      PER_IP, MHD_OPTION_CONNECTION_TIMEOUT, IDLE_S, MHD_OPTION_NOTIFY_CONNECTION, on_connection, NULL, MHD_OPTION_END);
  if (!s->d) {
    snprintf(err, errsz, "cannot listen on %s:%d (in use, or not an address of this machine)", addr, port);
    pthread_mutex_destroy(&s->mu);
    pthread_cond_destroy(&s->gone);
    free(s);
    return NULL;
  }
  return s;
}

void fc_http_set_ws_idle(fc_http *s, double seconds) {
  pthread_mutex_lock(&s->mu);
  s->ws_idle = seconds > 0.001 ? seconds : 0.001;
  pthread_mutex_unlock(&s->mu);
}

int fc_http_port(const fc_http *s) {
  const union MHD_DaemonInfo *i = MHD_get_daemon_info(s->d, MHD_DAEMON_INFO_BIND_PORT);
  return i ? (int)i->port : -1;
}

void fc_http_stop(fc_http *s) {
  if (!s) return;
  /* the sessions first: their sockets shut, their threads gone, then the daemon */
  pthread_mutex_lock(&s->mu);
  s->stopping = 1;
  for (int i = 0; i < WS_MAXSESS; i++)
    if (s->ws_sock[i] != MHD_INVALID_SOCKET) shutdown(s->ws_sock[i], SHUT_RDWR);
  while (s->nws > 0) pthread_cond_wait(&s->gone, &s->mu);
  pthread_mutex_unlock(&s->mu);
  MHD_stop_daemon(s->d);
  pthread_mutex_destroy(&s->mu);
  pthread_cond_destroy(&s->gone);
  free(s);
}

void fc_http_text(fc_http_reply *out, int status, const char *ctype, const char *text) {
  out->status = status;
  out->ctype = ctype;
  out->len = strlen(text);
  out->body = malloc(out->len + 1);
  if (out->body) memcpy(out->body, text, out->len + 1);
  else out->len = 0;
}

void fc_http_error(fc_http_reply *out, int status, const char *msg) {
  char *body = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&body, &len);
  if (!f) {
    fc_http_text(out, 500, "application/json", "{\"error\": \"out of memory\", \"status\": 500}\n");
    return;
  }
  fc_json j;
  fc_json_begin(&j, f, 0);
  fc_json_obj(&j, NULL);
  fc_json_str(&j, "error", msg);
  fc_json_int(&j, "status", status);
  fc_json_end(&j);
  fclose(f);
  fc_http_text(out, status, "application/json", body);
  free(body);
}
