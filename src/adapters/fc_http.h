/* fc_http.h: the adapter of libmicrohttpd, a local HTTP server for fingercap explore. A pool of
 * four threads on epoll (several browser tabs are served at once; each request is handled on its own);
 * GET (and HEAD) only; the request line and headers are size-limited, a request body is refused.
 * The handler sees the path and the query arguments, already URL-decoded, and fills a reply. */
#ifndef FC_HTTP_H
#define FC_HTTP_H

#include <stddef.h>

#define FC_HTTP_MAXARGS 64

typedef struct {
  int status;          /* HTTP status */
  const char *ctype;   /* Content-Type */
  char *body;          /* malloc'd (freed by the server), or NULL */
  size_t len;
  const char *cache;   /* Cache-Control, or NULL */
} fc_http_reply;

/* nargs query arguments (key, value; a key without value has ""); more than FC_HTTP_MAXARGS is a
   bad request the server answers itself */
typedef void (*fc_http_handler)(void *cls, const char *method, const char *path, int nargs, const char *const *keys,
                                const char *const *vals, fc_http_reply *out);

typedef struct fc_http fc_http;

/* listen on addr (an IPv4 address, "127.0.0.1" unless the user says otherwise) and port (0: any
   free port); NULL with a message on failure */
fc_http *fc_http_start(const char *addr, int port, fc_http_handler h, void *cls, char *err, size_t errsz);
int fc_http_port(const fc_http *s);
void fc_http_stop(fc_http *s);

/* a reply: body copied from text (status, type) */
void fc_http_text(fc_http_reply *out, int status, const char *ctype, const char *text);
/* a JSON error reply {"error": msg} with the message escaped for JSON */
void fc_http_error(fc_http_reply *out, int status, const char *msg);

#endif
