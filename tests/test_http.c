/* test_http.c: the explorer's server adapter. The WebSocket's handshake against RFC 6455's example,
 * the query splitting, and a session on a socket pair (frames of every length form, fragments,
 * pings, the protocol errors and their close codes); then a live server on a free port: a
 * session's calls answered as the handler answers them, a foreign origin and bad handshakes
 * refused, and the server stopped cleanly while a session is open. */
#include "fc_test.h"

#include <arpa/inet.h>
#include <pthread.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "fc_explore.h"
#include "fc_io.h"
#include "fc_http.h"
#include "fingercap.h"

/* a client's frame: FIN, opcode, masked with a fixed key */
static size_t client_frame(unsigned char *out, int fin, int op, const void *data, size_t n) {
  static const unsigned char key[4] = {0x37, 0xfa, 0x21, 0x3d};
  size_t h = 0;
  out[h++] = (unsigned char)((fin ? 0x80 : 0) | op);
  if (n < 126) out[h++] = (unsigned char)(0x80 | n);
  else if (n < 65536) {
    out[h++] = 0x80 | 126;
    out[h++] = (unsigned char)(n >> 8);
    out[h++] = (unsigned char)n;
  } else {
    out[h++] = 0x80 | 127;
    for (int i = 0; i < 8; i++) out[h++] = (unsigned char)((uint64_t)n >> (56 - 8 * i));
  }
  memcpy(out + h, key, 4);
  h += 4;
  for (size_t i = 0; i < n; i++) out[h + i] = ((const unsigned char *)data)[i] ^ key[i & 3];
  return h + n;
}

static void test_ws_accept_and_queries(void **u) {
  (void)u;
  char acc[29];
  /* RFC 6455 section 1.3's example */
  assert_int_equal(fc_ws_accept_key("dGhlIHNhbXBsZSBub25jZQ==", acc), 0);
  assert_string_equal(acc, "s3pPLMBiTxaQ9kYGzzhZRbK+xOo=");
  assert_int_equal(fc_ws_accept_key("short", acc), -1);
  assert_int_equal(fc_ws_accept_key(NULL, acc), -1);
  /* a query split and decoded */
  char q[] = "FDP=weight%3A10&ED=soft&&name=a+b%2&flag";
  const char *k[8], *v[8];
  assert_int_equal(fc_http_split_query(q, k, v, 8), 4);
  assert_string_equal(k[0], "FDP");
  assert_string_equal(v[0], "weight:10");
  assert_string_equal(k[1], "ED");
  assert_string_equal(v[1], "soft");
  assert_string_equal(k[2], "name");
  assert_string_equal(v[2], "a b%2");
  assert_string_equal(k[3], "flag");
  assert_string_equal(v[3], "");
  char q2[] = "a=1&b=2&c=3";
  assert_int_equal(fc_http_split_query(q2, k, v, 2), -1);
  assert_int_equal(fc_http_split_query(NULL, k, v, 2), 0);
}

/* the handler: echoes the path and its arguments; /api/slow takes 50 ms */
static double wait_s;
static int wait_cancelled, wait_done;

static void echo(void *cls, const char *method, const char *path, int n, const char *const *k, const char *const *v,
                 fc_http_reply *out) {
  (void)cls;
  if (!strcmp(path, "/api/slow")) usleep(50000);
  if (!strcmp(path, "/api/wait")) { /* a long call that asks whether to go on: up to 5 s */
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int cancelled = 0;
    for (int i = 0; i < 5000 && !(cancelled = fc_cancel_requested()); i++) usleep(1000);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    wait_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    wait_cancelled = cancelled;
    __atomic_store_n(&wait_done, 1, __ATOMIC_SEQ_CST);
  }
  if (!strcmp(path, "/api/missing")) {
    fc_http_error(out, 404, "no such call");
    return;
  }
  char b[2000];
  size_t o = (size_t)snprintf(b, sizeof b, "%s %s", method, path);
  for (int i = 0; i < n && o < sizeof b; i++) o += (size_t)snprintf(b + o, sizeof b - o, " %s=%s", k[i], v[i]);
  fc_http_text(out, 200, "text/plain", b);
}

static int dial(int port) {
  int s = socket(AF_INET, SOCK_STREAM, 0), one = 1;
  struct sockaddr_in a;
  memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_port = htons((uint16_t)port);
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  assert_int_equal(connect(s, (struct sockaddr *)&a, sizeof a), 0);
  setsockopt(s, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  struct timeval tv = {10, 0};
  setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return s;
}

/* the handshake with an Origin (NULL: none); the status line's code and the reply's headers */
static int handshake(int s, int port, const char *path, const char *origin, const char *version, char *head,
                     size_t hn) {
  char req[1000];
  snprintf(req, sizeof req,
           "GET %s HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: "
           "dGhlIHNhbXBsZSBub25jZQ==\r\n"
           "Sec-WebSocket-Version: %s\r\n%s%s%s\r\n",
           path, port, version, origin ? "Origin: " : "", origin ? origin : "", origin ? "\r\n" : "");
  assert_int_equal(send(s, req, strlen(req), 0), (ssize_t)strlen(req));
  size_t got = 0;
  head[0] = 0;
  while (got + 1 < hn && !strstr(head, "\r\n\r\n")) {
    ssize_t k = recv(s, head + got, 1, 0); /* byte by byte: nothing after the headers is taken */
    if (k <= 0) break;
    got += (size_t)k;
    head[got] = 0;
  }
  int code = 0;
  sscanf(head, "HTTP/1.1 %d", &code);
  return code;
}

/* one server frame: its opcode and payload (NUL-terminated) */
static int server_frame(int s, char *buf, size_t n) {
  unsigned char h[10];
  if (recv(s, h, 2, MSG_WAITALL) != 2) return -1;
  assert_false(h[1] & 0x80); /* a server's frames are not masked */
  size_t len = h[1] & 127;
  if (len == 126) {
    assert_int_equal(recv(s, h + 2, 2, MSG_WAITALL), 2);
    len = (size_t)h[2] << 8 | h[3];
  } else if (len == 127) {
    assert_int_equal(recv(s, h + 2, 8, MSG_WAITALL), 8);
    len = 0;
    for (int i = 0; i < 8; i++) len = len << 8 | h[2 + i];
  }
  assert_true(len < n);
  if (len && recv(s, buf, len, MSG_WAITALL) != (ssize_t)len) return -1;
  buf[len] = 0;
  return h[0] & 15;
}

static void say(int s, int fin, int op, const char *text) {
  static unsigned char f[70016];
  size_t n = client_frame(f, fin, op, text, strlen(text));
  assert_int_equal(send(s, f, n, 0), (ssize_t)n);
}

/* a session (fc_ws_session, wslay's framing) on one end of a socket pair, run on a thread */
typedef struct {
  int fd;
  const void *extra;
  size_t nextra;
  int rc;
} sess_arg;
static void *sess_run(void *u) {
  sess_arg *a = u;
  a->rc = fc_ws_session(a->fd, a->extra, a->nextra, echo, NULL, 5.0);
  return NULL;
}

/* bytes sent to a fresh session (in one write, or byte by byte), and its frames read until it
   closes: the close frame's code (0: a close without one; -1: no close frame), the text replies
   before it in texts (joined by newlines) */
static int ws_exchange(const unsigned char *b, size_t n, int bytewise, const void *extra, size_t nextra, char *texts,
                       size_t tn) {
  int sv[2];
  assert_int_equal(socketpair(AF_UNIX, SOCK_STREAM, 0, sv), 0);
  struct timeval tv = {10, 0};
  setsockopt(sv[0], SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sess_arg a = {sv[1], extra, nextra, 99};
  pthread_t th;
  assert_int_equal(pthread_create(&th, NULL, sess_run, &a), 0);
  for (size_t at = 0; at < n;) {
    size_t k = bytewise ? 1 : n - at;
    ssize_t w = send(sv[0], b + at, k, MSG_NOSIGNAL);
    if (w <= 0) break; /* the session closed before taking it all */
    at += (size_t)w;
  }
  static char buf[70000];
  int code = -1, op;
  size_t o = 0;
  texts[0] = 0;
  while ((buf[1] = 0, op = server_frame(sv[0], buf, sizeof buf)) >= 0) { /* an empty close leaves buf[1] 0 */
    if (op == 1) o += (size_t)snprintf(texts + o, o < tn ? tn - o : 0, "%s%s", o ? "\n" : "", buf);
    if (op == 8) {
      code = buf[0] || buf[1] ? ((unsigned char)buf[0] << 8) | (unsigned char)buf[1] : 0;
      break;
    }
    if (op == 1 && strchr(texts, '#')) break; /* the last call of a case that ends open */
  }
  close(sv[0]); /* the client gone: the session ends */
  pthread_join(th, NULL);
  close(sv[1]);
  assert_int_equal(a.rc, 0);
  return code;
}

/* the WebSocket's framing on a socket pair: every length form (in one write and byte by byte),
   fragments joined, a ping answered, the bytes read with the handshake taken first, and each
   protocol error closing the session with its code */
static void test_ws_session_framing(void **u) {
  (void)u;
  static unsigned char f[3 * 70016];
  static char text[70001], texts[8000], want[3000];
  const size_t lens[3] = {100, 300, 60000};
  for (int c = 0; c < 3; c++)
    for (int bytewise = 0; bytewise <= (lens[c] < 1000); bytewise++) {
      memset(text, 'a' + c, lens[c]);
      memcpy(text, "7 /api/e?x=", 11);
      text[lens[c]] = 0;
      size_t n = client_frame(f, 1, 1, text, lens[c]);
      n += client_frame(f + n, 1, 1, "8 /api/e?last=#", 15);
      assert_int_equal(ws_exchange(f, n, bytewise, NULL, 0, texts, sizeof texts), -1);
      snprintf(want, sizeof want, "7 200 GET /api/e x=%.*s", (int)(lens[c] - 11 < 1900 ? lens[c] - 11 : 1900),
               text + 11);
      if (strncmp(texts, want, strlen(want) < 1900 ? strlen(want) : 1900))
        fail_msg("length %zu (bytewise %d): %.80s", lens[c], bytewise, texts);
      assert_non_null(strstr(texts, "\n8 200 GET /api/e last=#"));
    }
  /* fragments with a ping between them; the first bytes already read with the handshake */
  size_t n = client_frame(f, 0, 1, "9 /api/mo", 9);
  size_t pre = n;
  n += client_frame(f + n, 1, 9, "ping!", 5);
  n += client_frame(f + n, 1, 0, "dels?x=#", 8);
  assert_int_equal(ws_exchange(f + pre, n - pre, 0, f, pre, texts, sizeof texts), -1);
  assert_string_equal(texts, "9 200 GET /api/models x=#");
  /* the protocol's errors, each closing the session with its code */
  static const struct {
    const char *what;
    int code;
  } bad[] = {{"unmasked", 1002},         {"reserved bit", 1002}, {"opcode 3", 1002},  {"over 64 kB", 1009},
             {"binary", 1003},           {"NUL byte", 1007},     {"bad UTF-8", 1007}, {"continuation first", 1002},
             {"text inside text", 1002}, {"close", 1000}};
  for (int i = 0; i < FC_N(bad); i++) {
    n = client_frame(f, 1, 1, "1 /api/e", 8);
    switch (i) {
    case 0: f[1] &= 0x7f; break;
    case 1: f[0] |= 0x40; break;
    case 2: f[0] = (unsigned char)((f[0] & 0xf0) | 3); break;
    case 3: memset(text, 'x', 70000), n = client_frame(f, 1, 1, text, 70000); break;
    case 4: n = client_frame(f, 1, 2, "x", 1); break;
    case 5: n = client_frame(f, 1, 1, "1 /api/e\0x", 10); break;
    case 6: n = client_frame(f, 1, 1, "1 /api/\xc3\x28", 9); break;
    case 7: n = client_frame(f, 1, 0, "1 /api/e", 8); break;
    case 8: n = client_frame(f, 0, 1, "1 /a", 4), n += client_frame(f + n, 1, 1, "1 /b", 4); break;
    case 9:
      n = client_frame(f, 1, 8,
                       "\x03\xe8"
                       "bye",
                       5);
      break;
    }
    int code = ws_exchange(f, n, 0, NULL, 0, texts, sizeof texts);
    if (code != bad[i].code) fail_msg("%s: closed with %d, expected %d", bad[i].what, code, bad[i].code);
    assert_string_equal(texts, ""); /* nothing answered */
  }
  /* a control frame fragmented or over 125 bytes: closed, without a code (wslay's frame layer) */
  n = client_frame(f, 0, 9, "abc", 3);
  assert_int_equal(ws_exchange(f, n, 0, NULL, 0, texts, sizeof texts), 0);
  n = client_frame(f, 1, 9, text, 126);
  assert_int_equal(ws_exchange(f, n, 0, NULL, 0, texts, sizeof texts), 0);
}

static void test_ws_live_server(void **u) {
  (void)u;
  char err[300], head[2000], buf[70000];
  fc_http *srv = fc_http_start("127.0.0.1", 0, echo, NULL, err, sizeof err);
  assert_non_null(srv);
  int port = fc_http_port(srv);
  char origin[64];
  snprintf(origin, sizeof origin, "http://127.0.0.1:%d", port);
  /* a session: calls answered in order, with their ids and statuses, fragments joined, pings
     answered */
  int s = dial(port);
  assert_int_equal(handshake(s, port, "/api/ws", origin, "13", head, sizeof head), 101);
  assert_non_null(strstr(head, "Sec-WebSocket-Accept: s3pPLMBiTxaQ9kYGzzhZRbK+xOo="));
  say(s, 1, 1, "17 /api/solve?FDP=weight%3A10&ED=soft");
  assert_int_equal(server_frame(s, buf, sizeof buf), 1);
  assert_string_equal(buf, "17 200 GET /api/solve FDP=weight:10 ED=soft");
  say(s, 1, 1, "18 /api/missing");
  assert_int_equal(server_frame(s, buf, sizeof buf), 1);
  assert_true(!strncmp(buf, "18 404 {\"error\": \"no such call\"", 31));
  say(s, 0, 1, "19 /api/mo");
  say(s, 1, 9, "ping!");
  assert_int_equal(server_frame(s, buf, sizeof buf), 10);
  assert_string_equal(buf, "ping!");
  say(s, 1, 0, "dels?x=1");
  assert_int_equal(server_frame(s, buf, sizeof buf), 1);
  assert_string_equal(buf, "19 200 GET /api/models x=1");
  say(s, 1, 1, "no id here");
  assert_int_equal(server_frame(s, buf, sizeof buf), 1);
  assert_true(!strncmp(buf, "0 400 ", 6));
  say(s, 1, 1, "20 /index.html");
  assert_int_equal(server_frame(s, buf, sizeof buf), 1);
  assert_true(!strncmp(buf, "20 400 ", 7)); /* files are not served over the socket */
  /* a second session at the same time is independent: the first's slow call does not hold it */
  int s2 = dial(port);
  assert_int_equal(handshake(s2, port, "/api/ws", NULL, "13", head, sizeof head), 101);
  say(s, 1, 1, "21 /api/slow");
  say(s2, 1, 1, "1 /api/fast");
  assert_int_equal(server_frame(s2, buf, sizeof buf), 1);
  assert_string_equal(buf, "1 200 GET /api/fast");
  assert_int_equal(server_frame(s, buf, sizeof buf), 1);
  assert_string_equal(buf, "21 200 GET /api/slow");
  /* a binary message ends the session with 1003, a close is answered */
  say(s2, 1, 2, "x");
  assert_int_equal(server_frame(s2, buf, sizeof buf), 8);
  assert_int_equal(((unsigned char)buf[0] << 8) | (unsigned char)buf[1], 1003);
  close(s2);
  /* refused handshakes: another origin, another version, another path; plain GETs still work */
  int s3 = dial(port);
  assert_int_equal(handshake(s3, port, "/api/ws", "http://evil.example", "13", head, sizeof head), 403);
  close(s3);
  s3 = dial(port);
  assert_int_equal(handshake(s3, port, "/api/ws", origin, "8", head, sizeof head), 426);
  close(s3);
  s3 = dial(port);
  assert_int_equal(handshake(s3, port, "/elsewhere", origin, "13", head, sizeof head), 404);
  close(s3);
  /* a page on another name (a rebinding site: Host and Origin both evil.example, a WebSocket
     upgrade or a plain GET), a foreign Origin, a cross-site fetch: 403; by address and as
     localhost: served */
  static const struct {
    const char *fmt;
    int status;
  } req[] = {
      {"GET /api/ws HTTP/1.1\r\nHost: evil.example:%d\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
       "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\nOrigin: "
       "http://evil.example:%d\r\n\r\n",
       403},
      {"GET /api/x HTTP/1.1\r\nHost: evil.example:%d\r\n\r\n", 403},
      {"GET /api/x HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nOrigin: http://evil.example:%d\r\n\r\n", 403},
      {"GET /api/x HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nSec-Fetch-Site: cross-site\r\n\r\n", 403},
      {"GET /api/x HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nOrigin: http://127.0.0.1:%d\r\nSec-Fetch-Site: "
       "same-origin\r\n\r\n",
       200},
      {"GET /api/x HTTP/1.1\r\nHost: localhost:%d\r\n\r\n", 200},
  };
  for (int i = 0; i < FC_N(req); i++) {
    char q[600];
    snprintf(q, sizeof q, req[i].fmt, port, port); /* a second port where the request names none: unused */
    s3 = dial(port);
    assert_int_equal(send(s3, q, strlen(q), 0), (ssize_t)strlen(q));
    ssize_t k = recv(s3, head, 12, MSG_WAITALL);
    assert_true(k == 12);
    head[12] = 0;
    if (atoi(head + 9) != req[i].status) fail_msg("request %d: %s (expected %d)", i, head, req[i].status);
    close(s3);
  }
  /* stopped with the first session still open: its socket is closed, the stop returns */
  fc_http_stop(srv);
  assert_true(server_frame(s, buf, sizeof buf) < 0 || recv(s, buf, 1, 0) <= 0);
  close(s);
}

/* the client's side of the wait call for 100 ms, then gone: the call learns it (fc_cancel_requested)
   and stops at once, over the WebSocket and over a plain request alike */
static void test_work_cancelled_when_client_leaves(void **u) {
  (void)u;
  char err[300], head[2000];
  fc_http *srv = fc_http_start("127.0.0.1", 0, echo, NULL, err, sizeof err);
  assert_non_null(srv);
  const int port = fc_http_port(srv);
  char origin[64];
  snprintf(origin, sizeof origin, "http://127.0.0.1:%d", port);
  for (int ws = 1; ws >= 0; ws--) {
    __atomic_store_n(&wait_done, 0, __ATOMIC_SEQ_CST);
    int s = dial(port);
    if (ws) {
      assert_int_equal(handshake(s, port, "/api/ws", origin, "13", head, sizeof head), 101);
      say(s, 1, 1, "1 /api/wait");
    } else {
      char q[200];
      snprintf(q, sizeof q, "GET /api/wait HTTP/1.1\r\nHost: 127.0.0.1:%d\r\n\r\n", port);
      assert_int_equal(send(s, q, strlen(q), 0), (ssize_t)strlen(q));
    }
    usleep(100000);
    close(s);
    for (int i = 0; i < 6000 && !__atomic_load_n(&wait_done, __ATOMIC_SEQ_CST); i++) usleep(1000);
    assert_int_equal(__atomic_load_n(&wait_done, __ATOMIC_SEQ_CST), 1);
    if (!wait_cancelled || wait_s > 1.0)
      fail_msg("%s: the call went on for %.2f s after its client left (cancelled %d)", ws ? "WebSocket" : "plain GET",
               wait_s, wait_cancelled);
  }
  /* a client that stays gets its whole answer: not cancelled */
  __atomic_store_n(&wait_done, 0, __ATOMIC_SEQ_CST);
  fc_cancel_set(NULL, NULL);
  int s = dial(port);
  assert_int_equal(handshake(s, port, "/api/ws", origin, "13", head, sizeof head), 101);
  say(s, 1, 1, "2 /api/slow");
  char buf[4096];
  assert_int_equal(server_frame(s, buf, sizeof buf), 1);
  assert_string_equal(buf, "2 200 GET /api/slow");
  close(s);
  fc_http_stop(srv);
}

/* a plain GET on a fresh connection: its status, and the time to its answer in ms */
static int probe(int port, double *ms) {
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int s = dial(port);
  char q[200], head[16];
  snprintf(q, sizeof q, "GET /api/x HTTP/1.1\r\nHost: 127.0.0.1:%d\r\n\r\n", port);
  assert_int_equal(send(s, q, strlen(q), 0), (ssize_t)strlen(q));
  ssize_t k = recv(s, head, 12, MSG_WAITALL);
  close(s);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  *ms = 1e3 * (double)(t1.tv_sec - t0.tv_sec) + 1e-6 * (double)(t1.tv_nsec - t0.tv_nsec);
  if (k != 12) return -1;
  head[12] = 0;
  return atoi(head + 9);
}

/* one local client cannot lock the others out: 40 half-open connections and 32 idle sessions
   leave the server answering a plain request within 50 ms; a 33rd session is refused with 503
   (the page falls back to plain requests); an idle session is closed (1001) and its slot reused */
static void test_server_limits(void **u) {
  (void)u;
  char err[300], head[2000], buf[4096];
  fc_http *srv = fc_http_start("127.0.0.1", 0, echo, NULL, err, sizeof err);
  assert_non_null(srv);
  const int port = fc_http_port(srv);
  char origin[64];
  snprintf(origin, sizeof origin, "http://127.0.0.1:%d", port);
  double ms;
  int half[40], ws[33];
  for (int i = 0; i < 40; i++) {
    half[i] = dial(port);
    assert_int_equal(send(half[i], "GET /api/x HTTP/1.1\r\nHo", 23, 0), 23); /* never finished */
  }
  assert_int_equal(probe(port, &ms), 200);
  if (ms > 50) fail_msg("with 40 half-open connections a request took %.1f ms", ms);
  for (int i = 0; i < 32; i++) {
    ws[i] = dial(port);
    if (handshake(ws[i], port, "/api/ws", origin, "13", head, sizeof head) != 101) fail_msg("session %d refused", i);
  }
  ws[32] = dial(port);
  assert_int_equal(handshake(ws[32], port, "/api/ws", origin, "13", head, sizeof head), 503);
  close(ws[32]);
  assert_int_equal(probe(port, &ms), 200);
  if (ms > 50) fail_msg("with 32 sessions and 40 half-open connections a request took %.1f ms", ms);
  for (int i = 0; i < 32; i++) close(ws[i]);
  for (int i = 0; i < 40; i++) close(half[i]);
  /* an idle session closed with 1001, and a new one served in its place */
  fc_http_set_ws_idle(srv, 0.3);
  int s = dial(port);
  assert_int_equal(handshake(s, port, "/api/ws", origin, "13", head, sizeof head), 101);
  struct timeval tv = {3, 0};
  setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  assert_int_equal(server_frame(s, buf, sizeof buf), 8);
  assert_int_equal(((unsigned char)buf[0] << 8) | (unsigned char)buf[1], 1001);
  close(s);
  s = dial(port);
  for (int tries = 0; tries < 50; tries++) { /* the closed session's slot is given back by its thread */
    int st = handshake(s, port, "/api/ws", origin, "13", head, sizeof head);
    if (st == 101) break;
    close(s);
    usleep(20000);
    s = dial(port);
  }
  say(s, 1, 1, "5 /api/solve?FDP=weight%3A10");
  assert_int_equal(server_frame(s, buf, sizeof buf), 1);
  assert_string_equal(buf, "5 200 GET /api/solve FDP=weight:10");
  close(s);
  fc_http_stop(srv);
}

static long rss_kb(void) {
  FILE *f = fopen("/proc/self/status", "r");
  char line[256];
  long kb = -1;
  while (f && fgets(line, sizeof line, f))
    if (!strncmp(line, "VmRSS:", 6)) kb = atol(line + 6);
  if (f) fclose(f);
  return kb;
}

/* the server's memory comes back near its baseline after rounds of expensive calls on concurrent
   sessions (each session a thread, each thread its own heap arena: 10 MB had grown to 471 MB and
   stayed), and a plain request is answered within 50 ms after them */
static void test_memory_after_expensive_calls(void **u) {
  (void)u;
  static fc_explore x;
  char err[600], head[2000], buf[1 << 16];
  assert_int_equal(fc_explore_init(&x, fc_explore_web_dir(), fc_model_dir(), "human", err, sizeof err), 0);
  fc_http *srv = fc_http_start("127.0.0.1", 0, fc_explore_handle, &x, err, sizeof err);
  assert_non_null(srv);
  const int port = fc_http_port(srv);
  char origin[64];
  snprintf(origin, sizeof origin, "http://127.0.0.1:%d", port);
  long base = -1, peak = 0;
  for (int round = 0; round < 4; round++) {
    int s[4];
    for (int i = 0; i < 4; i++) {
      s[i] = dial(port);
      assert_int_equal(handshake(s[i], port, "/api/ws", origin, "13", head, sizeof head), 101);
      say(s[i], 1, 1, "1 /api/coupling?fingers=300&steps=200");
    }
    for (int i = 0; i < 4; i++) {
      assert_int_equal(server_frame(s[i], buf, sizeof buf), 1);
      assert_true(!strncmp(buf, "1 200 ", 6));
      close(s[i]);
    }
    usleep(100000);
    long now = rss_kb();
    if (base < 0) base = now; /* after the first round: the libraries and the page loaded */
    if (now > peak) peak = now;
  }
  double ms;
  assert_int_equal(probe(port, &ms), 404);
  fprintf(stderr, "    resident after the first round %ld kB, at most %ld kB over three more (%.1f ms a request)\n",
          base, peak, ms);
#if defined(__SANITIZE_ADDRESS__)
  /* AddressSanitizer keeps freed memory in its quarantine (256 MB) by design, so the resident size
     says nothing here (its leak checker covers leaks): the plain build checks the growth */
  (void)base;
#else
  if (peak > base + 40000) fail_msg("resident memory grew from %ld kB to %ld kB over the rounds", base, peak);
#endif
  if (ms > 50) fail_msg("a request took %.1f ms after the rounds", ms);
  fc_http_stop(srv);
  fc_explore_free(&x);
}

/* the explorer takes a posture as a shipped name or four angles, never as a file: a name that the
   reader would open as a path (".ini" in it, a '/', a '.') is refused before anything is opened, so
   a file in the server's working folder is never read nor echoed */
static void test_explorer_opens_no_file(void **u) {
  (void)u;
  fc_explore x;
  char err[1400], cwd[600], dir[300];
  assert_int_equal(fc_explore_init(&x, NULL, fc_model_dir(), "human", err, sizeof err), 0);
  assert_non_null(getcwd(cwd, sizeof cwd));
  assert_int_equal(fc_scratch_make(dir, sizeof dir, "explore_files"), 0);
  assert_int_equal(chdir(dir), 0);
  fc_write_file("secret.ini", "[posture]\nab_deg = 0\nmcp_deg = 40\npip_deg = 40\ndip_deg = 10\n");
  static const struct {
    const char *from;
    int ok;
  } cases[] = {{"secret.ini", 0}, {"secret.ini.bak", 0}, {"./secret", 0},   {"../x", 0},
               {"se.cret", 0},    {"flexed", 1},         {"0,45,45,10", 1}, {"0,-30,95,10", 1}};
  for (int i = 0; i < FC_N(cases); i++) {
    const char *k[2] = {"from", "FDP"}, *v[2] = {cases[i].from, "weight:5"};
    const fc_model *m;
    fc_load ld;
    fc_state st;
    int status;
    char *cmd = NULL;
    err[0] = 0;
    int rc = fc_explore_solve(&x, 2, k, v, &m, &ld, &st, &status, &cmd, err, sizeof err);
    free(cmd);
    if (cases[i].ok && rc) fail_msg("from=%s refused: %s", cases[i].from, err);
    if (!cases[i].ok) {
      assert_int_equal(rc, 400);
      assert_non_null(strstr(err, "no file paths"));
      assert_null(strstr(err, "mcp_deg")); /* nothing of the file echoed */
    }
  }
  assert_int_equal(chdir(cwd), 0);
  fc_scratch_remove(dir);
  fc_explore_free(&x);
}

/* the palmar maximum of the exact static set at a posture, read from a forces answer's JSON text */
static double exact_palmar(const char *json) {
  const char *e = strstr(json, "\"exact\": {");
  assert_non_null(e);
  const char *p = strstr(e, "\"palmar\": {\"force\": ");
  assert_non_null(p);
  return atof(p + strlen("\"palmar\": {\"force\": "));
}

/* one set, one name: the exact static palmar maximum at the flexed posture (paralysed DI and PI too) is
   the same number from the command line's JSON, the explorer's /api/forces and the C library's forces
   call (which Python calls); the explorer takes no parameter file by path, the library does */
static void test_same_palmar_everywhere(void **u) {
  (void)u;
  static const char *const withouts[2] = {NULL, "DI,PI"};
  fc_explore x;
  char err[1400];
  assert_int_equal(fc_explore_init(&x, NULL, fc_model_dir(), "human", err, sizeof err), 0);
  fingercap_ctx *c = fingercap_open("human", NULL, err, sizeof err);
  assert_non_null(c);
  for (int w = 0; w < 2; w++) {
    char args[300], out[200], e2[200];
    snprintf(out, sizeof out, "%s", fc_tmp("palmar.json"));
    snprintf(e2, sizeof e2, "%s", fc_tmp("palmar.err"));
    snprintf(args, sizeof args, "forces --posture flexed --samples 1 --json%s%s", withouts[w] ? " --without " : "",
             withouts[w] ? withouts[w] : "");
    assert_int_equal(fc_run_cli(args, out, e2), 0);
    FILE *f = fopen(out, "r");
    static char cli[1 << 20];
    size_t k = fread(cli, 1, sizeof cli - 1, f);
    cli[k] = 0;
    fclose(f);
    const double ref = exact_palmar(cli);
    const char *keys[3] = {"posture", "set", "without"}, *vals[3] = {"flexed", "both", withouts[w]};
    const int n = withouts[w] ? 3 : 2;
    fc_http_reply r = {0, NULL, NULL, 0, NULL};
    fc_explore_handle(&x, "GET", "/api/forces", n, keys, vals, &r);
    assert_int_equal(r.status, 200);
    char *body = realloc(r.body, r.len + 1);
    body[r.len] = 0;
    assert_float_equal(exact_palmar(body), ref, 1e-9 * (1 + ref));
    assert_non_null(strstr(body, "\"torque_map\": {"));
    assert_null(strstr(body, "\"static\"")); /* one key per set */
    free(body);
    char *json = NULL;
    assert_int_equal(fingercap_call(c, "forces", n, keys, vals, &json), FINGERCAP_OK);
    assert_float_equal(exact_palmar(json), ref, 1e-9 * (1 + ref));
    fingercap_free(json);
  }
  /* what was asked, no more: the sets left out have no key; exact=0 leaves out the exact maxima */
  {
    static const struct {
      const char *set, *exact;
      int compliant, torque_map, exact_key, status;
    } cases[] = {{"compliant", NULL, 1, 0, 0, 200},  {"torque_map", "0", 0, 1, 0, 200},
                 {"torque_map", NULL, 0, 1, 1, 200}, {"both", "0", 1, 1, 0, 200},
                 {"both", "1", 1, 1, 1, 200},        {"both", "yes", 0, 0, 0, 400}};
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
      const char *ck[4] = {"model", "posture", "set", "exact"},
                 *cv[4] = {"human", "flexed", cases[i].set, cases[i].exact};
      fc_http_reply cr = {0, NULL, NULL, 0, NULL};
      fc_explore_handle(&x, "GET", "/api/forces", cases[i].exact ? 4 : 3, ck, cv, &cr);
      char *b = realloc(cr.body, cr.len + 1);
      b[cr.len] = 0;
      if (cr.status != cases[i].status) fail_msg("set=%s exact=%s: status %d", cases[i].set, cases[i].exact, cr.status);
      if (cr.status == 200 && ((strstr(b, "\"compliant\": {") != NULL) != cases[i].compliant ||
                               (strstr(b, "\"torque_map\": {") != NULL) != cases[i].torque_map ||
                               (strstr(b, "\"exact\": {") != NULL) != cases[i].exact_key))
        fail_msg("set=%s exact=%s: the sets in the reply are not those asked for: %.300s", cases[i].set,
                 cases[i].exact ? cases[i].exact : "(default)", b);
      free(b);
    }
  }
  /* threads: 1 gives the default's (two threads') reply to the byte; 0 is refused, the key named */
  {
    char *body[2] = {NULL, NULL};
    for (int t = 0; t < 3; t++) {
      const char *ck[2] = {"posture", "threads"}, *cv[2] = {"flexed", t == 1 ? "1" : "0"};
      fc_http_reply cr = {0, NULL, NULL, 0, NULL};
      fc_explore_handle(&x, "GET", "/api/forces", t == 0 ? 1 : 2, ck, cv, &cr);
      char *b = realloc(cr.body, cr.len + 1);
      b[cr.len] = 0;
      assert_int_equal(cr.status, t == 2 ? 400 : 200);
      if (t == 2) {
        assert_non_null(strstr(b, "threads"));
        free(b);
      } else body[t] = b;
    }
    /* the replies' command lines name the same call; every number is the same */
    assert_string_equal(body[0], body[1]);
    free(body[0]);
    free(body[1]);
  }
  /* a request's work is capped, the limit named: fingers x steps */
  {
    const char *ck[2] = {"fingers", "steps"}, *cv[2] = {"2000", "10000"};
    fc_http_reply cr = {0, NULL, NULL, 0, NULL};
    fc_explore_handle(&x, "GET", "/api/coupling", 2, ck, cv, &cr);
    assert_int_equal(cr.status, 400);
    char *b = realloc(cr.body, cr.len + 1);
    b[cr.len] = 0;
    assert_non_null(strstr(b, "at most 120000 steady states a request"));
    free(b);
  }
  /* a model by path: refused by the server's context, taken by the library's */
  char dir[300], path[400];
  assert_int_equal(fc_scratch_make(dir, sizeof dir, "model_path"), 0);
  snprintf(path, sizeof path, "%s/mine.ini", dir);
  fc_model m;
  load_builtin(&m, "brook");
  char *text = fc_model_print(&m);
  fc_write_file(path, text);
  free(text);
  fc_model_free(&m);
  const char *keys[2] = {"model", "FDP"}, *vals[2] = {path, "weight:5"};
  fc_http_reply r = {0, NULL, NULL, 0, NULL};
  fc_explore_handle(&x, "GET", "/api/solve", 2, keys, vals, &r);
  assert_int_equal(r.status, 400);
  free(r.body);
  char *json = NULL;
  assert_int_equal(fingercap_call(c, "solve", 2, keys, vals, &json), FINGERCAP_OK);
  assert_non_null(strstr(json, "\"model\": \"brook\""));
  fingercap_free(json);
  /* geometry=0: the state's fields, the same bytes as with the geometry up to it, and no geometry;
     a value that is not 0 or 1 refused */
  const char *gk[3] = {"from", "FDP", "geometry"}, *gv[3] = {"flexed", "weight:10", "0"};
  char *with = NULL, *without = NULL;
  assert_int_equal(fingercap_call(c, "solve", 2, gk, gv, &with), FINGERCAP_OK);
  assert_int_equal(fingercap_call(c, "solve", 3, gk, gv, &without), FINGERCAP_OK);
  const char *g = strstr(with, ",\n \"geometry\"");
  assert_non_null(g);
  assert_null(strstr(without, "\"geometry\""));
  assert_int_equal(strncmp(with, without, (size_t)(g - with)), 0);
  assert_string_equal(without + (g - with), "}\n");
  assert_true(strlen(without) * 3 < strlen(with));
  fingercap_free(with);
  fingercap_free(without);
  gv[2] = "2";
  assert_int_not_equal(fingercap_call(c, "solve", 3, gk, gv, &without), FINGERCAP_OK);
  assert_non_null(strstr(without, "geometry: expected 1"));
  fingercap_free(without);
  /* more arguments than a request may have: refused, not cut (one past the limit would go unread) */
  const char *mk[FC_HTTP_MAXARGS + 1], *mv[FC_HTTP_MAXARGS + 1];
  for (int i = 0; i <= FC_HTTP_MAXARGS; i++) mk[i] = "FDP", mv[i] = "weight:1";
  mk[FC_HTTP_MAXARGS] = "bogus";
  assert_int_not_equal(fingercap_call(c, "solve", FC_HTTP_MAXARGS + 1, mk, mv, &without), FINGERCAP_OK);
  assert_non_null(strstr(without, "too many arguments"));
  fingercap_free(without);
  fc_rmdir(dir);
  fingercap_close(c);
  fc_explore_free(&x);
}

int test_http_group(int *n) {
  const struct CMUnitTest t[] = {cmocka_unit_test(test_ws_accept_and_queries),
                                 cmocka_unit_test(test_ws_session_framing),
                                 cmocka_unit_test(test_ws_live_server),
                                 cmocka_unit_test(test_server_limits),
                                 cmocka_unit_test(test_work_cancelled_when_client_leaves),
                                 cmocka_unit_test(test_memory_after_expensive_calls),
                                 cmocka_unit_test(test_explorer_opens_no_file),
                                 cmocka_unit_test(test_same_palmar_everywhere)};
  *n = FC_N(t);
  return cmocka_run_group_tests_name("http", t, NULL, NULL);
}
