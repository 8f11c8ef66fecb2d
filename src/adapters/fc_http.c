/* fc_http.c: libmicrohttpd behind fc_http.h. */
#define _GNU_SOURCE /* POLLRDHUP: a client that closed its side */
#include "fc_http.h"

#include "fc_dl.h"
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

#include <malloc.h>
#include <time.h>
#include <sys/time.h>

#include <microhttpd.h>
#include <wslay/wslay.h>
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
  const fc_dl_sym sym[] = {{(void **)&mhd.start_daemon, "MHD_start_daemon"},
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
  fc_dl_open(FC_MHD_SONAME, "libmicrohttpd.so", 0, "libmicrohttpd", "libmicrohttpd12", sym,
             (int)(sizeof sym / sizeof *sym), mhd_err, sizeof mhd_err);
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

/* The framing is wslay's (its event API: frames parsed and checked, masks, fragments joined,
   pings answered, close codes); this file does the handshake, the poll loop and the calls.
   wslay is opened with libmicrohttpd, when a server starts, by its soname. */
#ifndef FC_WSLAY_SONAME
#define FC_WSLAY_SONAME "libwslay.so.1"
#endif
static struct {
  int (*server_init)(wslay_event_context_ptr *, const struct wslay_event_callbacks *, void *);
  void (*context_free)(wslay_event_context_ptr);
  void (*set_max_recv)(wslay_event_context_ptr, uint64_t);
  int (*recv)(wslay_event_context_ptr);
  int (*send)(wslay_event_context_ptr);
  int (*queue_msg)(wslay_event_context_ptr, const struct wslay_event_msg *);
  int (*queue_close)(wslay_event_context_ptr, uint16_t, const uint8_t *, size_t);
  void (*set_error)(wslay_event_context_ptr, int);
  int (*want_read)(wslay_event_context_ptr);
  int (*want_write)(wslay_event_context_ptr);
  int (*close_sent)(wslay_event_context_ptr);
} wsl;
static pthread_once_t wsl_once = PTHREAD_ONCE_INIT;
static char wsl_err[300];

static void wsl_open(void) {
  const fc_dl_sym sym[] = {{(void **)&wsl.server_init, "wslay_event_context_server_init"},
                           {(void **)&wsl.context_free, "wslay_event_context_free"},
                           {(void **)&wsl.set_max_recv, "wslay_event_config_set_max_recv_msg_length"},
                           {(void **)&wsl.recv, "wslay_event_recv"},
                           {(void **)&wsl.send, "wslay_event_send"},
                           {(void **)&wsl.queue_msg, "wslay_event_queue_msg"},
                           {(void **)&wsl.queue_close, "wslay_event_queue_close"},
                           {(void **)&wsl.set_error, "wslay_event_set_error"},
                           {(void **)&wsl.want_read, "wslay_event_want_read"},
                           {(void **)&wsl.want_write, "wslay_event_want_write"},
                           {(void **)&wsl.close_sent, "wslay_event_get_close_sent"}};
  fc_dl_open(FC_WSLAY_SONAME, "libwslay.so", 0, "wslay", "libwslay1", sym, (int)(sizeof sym / sizeof *sym), wsl_err,
             sizeof wsl_err);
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

/* one session's state, as wslay's callbacks see it */
typedef struct {
  int fd;
  fc_http_handler h;
  void *cls;
  const unsigned char *pre; /* what the client sent after its handshake, read with it */
  size_t npre;
} ws_io;

static ssize_t ws_recv_cb(wslay_event_context_ptr ctx, uint8_t *buf, size_t len, int flags, void *u) {
  (void)flags;
  ws_io *io = u;
  if (io->npre) {
    size_t k = io->npre < len ? io->npre : len;
    memcpy(buf, io->pre, k);
    io->pre += k;
    io->npre -= k;
    return (ssize_t)k;
  }
  ssize_t k;
  while ((k = recv(io->fd, buf, len, MSG_DONTWAIT)) < 0 && errno == EINTR) {}
  if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) wsl.set_error(ctx, WSLAY_ERR_WOULDBLOCK);
  else if (k <= 0) wsl.set_error(ctx, WSLAY_ERR_CALLBACK_FAILURE); /* closed, or broken */
  return k > 0 ? k : -1;
}

/* blocking: a reply is written whole before the next message is read */
static ssize_t ws_send_cb(wslay_event_context_ptr ctx, const uint8_t *data, size_t len, int flags, void *u) {
  const ws_io *io = u;
  ssize_t k;
  /* a frame's header held for its payload: one segment (two would wait on the peer's delayed ACK) */
  const int more = (flags & WSLAY_MSG_MORE) ? MSG_MORE : 0;
  while ((k = send(io->fd, data, len, MSG_NOSIGNAL | more)) < 0 && errno == EINTR) {}
  if (k < 0)
    wsl.set_error(ctx, errno == EAGAIN || errno == EWOULDBLOCK ? WSLAY_ERR_WOULDBLOCK : WSLAY_ERR_CALLBACK_FAILURE);
  return k;
}

static void ws_close(wslay_event_context_ptr ctx, int code, const char *why) {
  wsl.queue_close(ctx, (uint16_t)code, (const uint8_t *)why, strlen(why));
}

static void ws_on_msg(wslay_event_context_ptr ctx, const struct wslay_event_on_msg_recv_arg *m, void *u) {
  const ws_io *io = u;
  if (m->opcode == WSLAY_BINARY_FRAME) ws_close(ctx, 1003, "text messages only");
  if (m->opcode != WSLAY_TEXT_FRAME) return; /* close, ping and pong: wslay answers */
  if (memchr(m->msg, 0, m->msg_length)) {
    ws_close(ctx, 1007, "a NUL byte in a text message");
    return;
  }
  char *msg = malloc(m->msg_length + 1), *rep = NULL;
  size_t rl = 0;
  if (msg) {
    memcpy(msg, m->msg, m->msg_length);
    msg[m->msg_length] = 0;
    ws_call_fd(io->h, io->cls, io->fd, msg, &rep, &rl);
  }
  struct wslay_event_msg out = {WSLAY_TEXT_FRAME, (const uint8_t *)rep, rl};
  if (!rep || wsl.queue_msg(ctx, &out)) ws_close(ctx, 1011, "out of memory");
  free(rep);
  free(msg);
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int fc_ws_session(int fd, const void *extra, size_t nextra, fc_http_handler h, void *cls, double idle_s) {
  pthread_once(&wsl_once, wsl_open);
  if (!wsl.server_init) return -1;
  ws_io io = {fd, h, cls, extra, nextra};
  struct wslay_event_callbacks cb = {ws_recv_cb, ws_send_cb, NULL, NULL, NULL, NULL, ws_on_msg};
  wslay_event_context_ptr ctx;
  if (wsl.server_init(&ctx, &cb, &io)) return -1;
  wsl.set_max_recv(ctx, FC_WS_MAXMSG);
  int fl = fcntl(fd, F_GETFL), one = 1;
  if (fl != -1) fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  double last = now_s();
  int idle_closed = 0;
  while (wsl.want_read(ctx) || wsl.want_write(ctx)) {
    if (wsl.want_write(ctx) && wsl.send(ctx)) break;
    if (wsl.close_sent(ctx)) break; /* ours, or the answer to the client's: the connection ends */
    double left = idle_s - (now_s() - last);
    if (left <= 0) { /* idle: the slot back for another tab */
      if (idle_closed++) break;
      ws_close(ctx, 1001, "idle for too long");
      continue;
    }
    struct pollfd p = {fd, POLLIN, 0};
    int r = io.npre ? 1 : poll(&p, 1, (int)(left * 1000) + 1);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    if (r == 0) continue;
    last = now_s();
    if (wsl.recv(ctx)) { /* broken by the client (its close queued, sent if the socket takes it), or gone */
      if (wsl.want_write(ctx)) wsl.send(ctx);
      break;
    }
  }
  wsl.context_free(ctx);
  return 0;
}

typedef struct {
  fc_http *s;
  struct MHD_UpgradeResponseHandle *urh;
  MHD_socket sock;
  int slot;
  size_t nextra;
  unsigned char extra[]; /* what came after the handshake */
} ws_sess;

static void *ws_run(void *u) {
  ws_sess *w = u;
  fc_ws_session((int)w->sock, w->extra, w->nextra, w->s->h, w->s->cls, w->s->ws_idle);
  MHD_upgrade_action(w->urh, MHD_UPGRADE_ACTION_CLOSE);
  fc_http *s = w->s;
  pthread_mutex_lock(&s->mu);
  s->ws_sock[w->slot] = MHD_INVALID_SOCKET;
  s->nws--;
  pthread_cond_broadcast(&s->gone);
  pthread_mutex_unlock(&s->mu);
  free(w);
  return NULL;
}

static void on_upgraded(void *cls, struct MHD_Connection *c, void *con_cls, const char *extra, size_t nextra,
                        MHD_socket sock, struct MHD_UpgradeResponseHandle *urh) {
  (void)c;
  (void)con_cls;
  fc_http *s = cls;
  ws_sess *w = calloc(1, sizeof *w + nextra);
  pthread_mutex_lock(&s->mu);
  int slot = -1;
  for (int i = 0; i < WS_MAXSESS && !s->stopping; i++)
    if (s->ws_sock[i] == MHD_INVALID_SOCKET) {
      slot = i;
      break;
    }
  pthread_t th;
  if (!w || slot < 0) goto refuse;
  w->s = s;
  w->urh = urh;
  w->sock = sock;
  w->nextra = nextra;
  w->slot = slot;
  if (nextra) memcpy(w->extra, extra, nextra);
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
