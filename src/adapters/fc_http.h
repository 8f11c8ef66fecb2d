/* fc_http.h: the adapter of libmicrohttpd, a local HTTP server for fingercap explore. A pool of
 * four threads on epoll (several browser tabs are served at once; each request is handled on its own);
 * GET (and HEAD) only, and a WebSocket for the page's calls; the request line and headers are
 * size-limited, a request body is refused.
 * The handler sees the path and the query arguments, already URL-decoded, and fills a reply. */
#ifndef FC_HTTP_H
#define FC_HTTP_H

#include <stddef.h>

#define FC_HTTP_MAXARGS 64

typedef struct {
  int status;        /* HTTP status */
  const char *ctype; /* Content-Type */
  char *body;        /* malloc'd (freed by the server), or NULL */
  size_t len;
  const char *cache; /* Cache-Control, or NULL */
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
/* a WebSocket session that sends nothing for this long is closed (1001; default 600 s) */
void fc_http_set_ws_idle(fc_http *s, double seconds);
void fc_http_stop(fc_http *s);

/* the WebSocket at /api/ws (RFC 6455; only from the page's own origin): each text message
   "ID /api/CALL?QUERY" is answered by the handler as the GET of that path would be, with the text
   message "ID STATUS BODY". One connection serves a tab's calls without a request's set-up in
   the browser; a session runs on its own thread. */
#define FC_WS_MAXMSG 65536 /* bytes of a message; a larger one closes the session (1009) */

/* "k=v&k2=v2" split in place, keys and values percent-decoded ("+" a space): the count, or -1
   when there are more than max */
int fc_http_split_query(char *q, const char **keys, const char **vals, int max);

/* Sec-WebSocket-Accept for a Sec-WebSocket-Key (base64 of SHA-1 of it and the RFC's GUID): 0, or
   -1 when the key is not 24 characters */
int fc_ws_accept_key(const char *key, char out[29]);
/* a WebSocket session on the connected socket fd, after its handshake (extra: the bytes the
   client sent after it, already read), until either side closes it or it is idle for idle_s
   seconds (1001): the framing by wslay, each text message answered as above. 0, or -1 when wslay
   cannot be loaded. */
int fc_ws_session(int fd, const void *extra, size_t nextra, fc_http_handler h, void *cls, double idle_s);

/* a reply: body copied from text (status, type) */
void fc_http_text(fc_http_reply *out, int status, const char *ctype, const char *text);
/* a JSON error reply {"error": msg} with the message escaped for JSON */
void fc_http_error(fc_http_reply *out, int status, const char *msg);

#endif
