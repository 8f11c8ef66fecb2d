/* fc_http.c: libmicrohttpd behind fc_http.h. */
#include "fc_http.h"

#include "fc_json.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>

#include <microhttpd.h>

struct fc_http {
  struct MHD_Daemon *d;
  fc_http_handler h;
  void *cls;
};

typedef struct {
  int n, over;
  const char *k[FC_HTTP_MAXARGS], *v[FC_HTTP_MAXARGS];
} args;

static enum MHD_Result collect(void *cls, enum MHD_ValueKind kind, const char *key, const char *value) {
  (void)kind;
  args *a = cls;
  if (a->n == FC_HTTP_MAXARGS) { a->over = 1; return MHD_NO; }
  a->k[a->n] = key ? key : "";
  a->v[a->n] = value ? value : "";
  a->n++;
  return MHD_YES;
}

static enum MHD_Result send_reply(struct MHD_Connection *c, fc_http_reply *r) {
  struct MHD_Response *resp = MHD_create_response_from_buffer(r->len, r->body ? r->body : (void *)"", r->body ? MHD_RESPMEM_MUST_FREE : MHD_RESPMEM_PERSISTENT);
  if (!resp) { free(r->body); return MHD_NO; }
  MHD_add_response_header(resp, "Content-Type", r->ctype ? r->ctype : "text/plain; charset=utf-8");
  MHD_add_response_header(resp, "Cache-Control", r->cache ? r->cache : "no-store");
  MHD_add_response_header(resp, "X-Content-Type-Options", "nosniff");
  enum MHD_Result ret = MHD_queue_response(c, (unsigned)r->status, resp);
  MHD_destroy_response(resp);
  return ret;
}

static enum MHD_Result on_request(void *cls, struct MHD_Connection *c, const char *url, const char *method, const char *version,
                                  const char *upload, size_t *upload_size, void **state) {
  (void)version; (void)upload;
  fc_http *s = cls;
  static int first;
  if (*state == NULL) { *state = &first; return MHD_YES; } /* headers seen; wait for the body */
  fc_http_reply r = {0, NULL, NULL, 0, NULL};
  if (*upload_size) { /* a body: never expected (every call is a GET) */
    *upload_size = 0;
    return MHD_YES;
  }
  if (strcmp(method, "GET") && strcmp(method, "HEAD")) {
    fc_http_error(&r, 405, "only GET requests are served");
    return send_reply(c, &r);
  }
  args a;
  a.n = 0; a.over = 0;
  MHD_get_connection_values(c, MHD_GET_ARGUMENT_KIND, collect, &a);
  if (a.over) {
    char msg[96];
    snprintf(msg, sizeof msg, "too many query arguments (at most %d)", FC_HTTP_MAXARGS);
    fc_http_error(&r, 400, msg);
    return send_reply(c, &r);
  }
  s->h(s->cls, method, url, a.n, a.k, a.v, &r);
  return send_reply(c, &r);
}

/* every connection without Nagle's delay: a reply is small and wanted at once */
static void on_connection(void *cls, struct MHD_Connection *c, void **socket_context, enum MHD_ConnectionNotificationCode toe) {
  (void)cls; (void)socket_context;
  if (toe != MHD_CONNECTION_NOTIFY_STARTED) return;
  const union MHD_ConnectionInfo *ci = MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
  int one = 1;
  if (ci) setsockopt(ci->connect_fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

fc_http *fc_http_start(const char *addr, int port, fc_http_handler h, void *cls, char *err, size_t errsz) {
  struct sockaddr_in sa;
  memset(&sa, 0, sizeof sa);
  sa.sin_family = AF_INET;
  sa.sin_port = htons((uint16_t)port);
  if (inet_pton(AF_INET, addr, &sa.sin_addr) != 1) { snprintf(err, errsz, "--listen %s: expected an IPv4 address such as 127.0.0.1", addr); return NULL; }
  fc_http *s = calloc(1, sizeof *s);
  if (!s) { snprintf(err, errsz, "out of memory"); return NULL; }
  s->h = h; s->cls = cls;
  /* four threads on epoll (thread per connection cost the browser milliseconds a request); a
     request line with its headers in 32 kB; at most 64 connections, 16 from one address; idle
     connections closed after 60 s */
  s->d = MHD_start_daemon(MHD_USE_EPOLL_INTERNAL_THREAD | MHD_USE_TURBO, (uint16_t)port, NULL, NULL,
                          on_request, s, MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&sa, MHD_OPTION_CONNECTION_MEMORY_LIMIT, (size_t)32768,
                          MHD_OPTION_THREAD_POOL_SIZE, 4u, MHD_OPTION_CONNECTION_LIMIT, 64u, MHD_OPTION_PER_IP_CONNECTION_LIMIT, 16u, MHD_OPTION_CONNECTION_TIMEOUT, 60u,
                          MHD_OPTION_NOTIFY_CONNECTION, on_connection, NULL, MHD_OPTION_END);
  if (!s->d) { snprintf(err, errsz, "cannot listen on %s:%d (in use, or not an address of this machine)", addr, port); free(s); return NULL; }
  return s;
}

int fc_http_port(const fc_http *s) {
  const union MHD_DaemonInfo *i = MHD_get_daemon_info(s->d, MHD_DAEMON_INFO_BIND_PORT);
  return i ? (int)i->port : -1;
}

void fc_http_stop(fc_http *s) {
  if (!s) return;
  MHD_stop_daemon(s->d);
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
  if (!f) { fc_http_text(out, 500, "application/json", "{\"error\": \"out of memory\", \"status\": 500}\n"); return; }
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
