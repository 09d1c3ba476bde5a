/* SPDX-License-Identifier: BSD-2-Clause */
/* view_srv.c -- the viewer's live server (msk_view.h): GNU libmicrohttpd
 * serving the page at /, Server-Sent Events at /stream and the newest state
 * at /state (the page's pull: one state per drawn frame), nothing else.
 * One thread per connection; a stream client waits for the newest event
 * (a slow client skips to it, never blocks the sender). */
#include "msk_view.h"

#include <arpa/inet.h>
#include <errno.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

struct msk_view_srv {
	struct MHD_Daemon *d;
	char *page;
	size_t npage;
	pthread_mutex_t mu;
	pthread_cond_t cv;
	char *ev;               /* the newest event ("data: ...\n\n") */
	size_t nev;
	long seq;               /* events pushed */
	int clients, closing, ended;
	long served;
};

struct client {
	msk_view_srv *s;
	long seq;               /* last event taken */
	char *buf;              /* event being sent */
	size_t n, off;
	int endsent;
};

static ssize_t stream_read(void *cls, uint64_t pos, char *out, size_t max)
{
	struct client *c = cls;
	msk_view_srv *s = c->s;
	size_t k;
	(void)pos;
	if (c->off == c->n) {
		struct timespec ts;
		pthread_mutex_lock(&s->mu);
		if (s->ended && s->seq == c->seq) {
			/* the input ended: say so once, then close the stream */
			static const char ev[] = "event: end\ndata: {}\n\n";
			pthread_mutex_unlock(&s->mu);
			if (c->endsent || max < sizeof ev - 1) return MHD_CONTENT_READER_END_OF_STREAM;
			memcpy(out, ev, sizeof ev - 1);
			c->endsent = 1;
			return (ssize_t)(sizeof ev - 1);
		}
		while (!s->closing && !s->ended && s->seq == c->seq) {
			clock_gettime(CLOCK_REALTIME, &ts);
			ts.tv_nsec += 200000000;
			if (ts.tv_nsec >= 1000000000) { ts.tv_sec++; ts.tv_nsec -= 1000000000; }
			pthread_cond_timedwait(&s->cv, &s->mu, &ts);
			if (s->seq == c->seq && !s->closing && !s->ended) {
				/* a comment line keeps the connection checked (a gone
				 * client is seen at this write) */
				pthread_mutex_unlock(&s->mu);
				if (max < 3) return 0;
				memcpy(out, ":\n\n", 3);
				return 3;
			}
		}
		if (s->closing) { pthread_mutex_unlock(&s->mu); return MHD_CONTENT_READER_END_OF_STREAM; }
		if (s->seq == c->seq) { pthread_mutex_unlock(&s->mu); return stream_read(cls, pos, out, max); }
		free(c->buf);
		c->buf = malloc(s->nev);
		if (!c->buf) { pthread_mutex_unlock(&s->mu); return MHD_CONTENT_READER_END_WITH_ERROR; }
		memcpy(c->buf, s->ev, s->nev);
		c->n = s->nev;
		c->off = 0;
		c->seq = s->seq;
		s->served++;
		pthread_mutex_unlock(&s->mu);
	}
	k = c->n - c->off;
	if (k > max) k = max;
	memcpy(out, c->buf + c->off, k);
	c->off += k;
	return (ssize_t)k;
}

/* /state?after=N: the newest event's JSON once there is one after N (the
 * page asks again when it has drawn it: no backlog can build up in socket
 * buffers), {"end":1} when the input ended with nothing newer, {} after
 * 10 s without one */
static ssize_t state_read(void *cls, uint64_t pos, char *out, size_t max)
{
	struct client *c = cls;
	msk_view_srv *s = c->s;
	size_t k;
	(void)pos;
	if (!c->buf) {
		struct timespec dl;
		const char *body = "{}";
		size_t nb = 2;
		clock_gettime(CLOCK_REALTIME, &dl);
		dl.tv_sec += 10;
		pthread_mutex_lock(&s->mu);
		while (!s->closing && !s->ended && s->seq <= c->seq)
			if (pthread_cond_timedwait(&s->cv, &s->mu, &dl) == ETIMEDOUT) break;
		if (s->seq > c->seq && s->ev && s->nev > 10 && s->ev[6] == '{') {
			/* {"ev":<this event's number, the next after=>, then the
			 * event's own object ("data: {...}\n\n") */
			char h[40];
			int nh = snprintf(h, sizeof h, "{\"ev\":%ld,", s->seq);
			nb = s->nev - 9;
			if ((c->buf = malloc((size_t)nh + nb + 1))) {
				memcpy(c->buf, h, (size_t)nh);
				memcpy(c->buf + nh, s->ev + 7, nb);
				c->n = (size_t)nh + nb;
			}
			s->served++;
			body = NULL;
		} else if (s->ended) {
			body = "{\"end\":1}";
			nb = strlen(body);
		}
		if (body && (c->buf = malloc(nb + 1))) { memcpy(c->buf, body, nb); c->n = nb; }
		pthread_mutex_unlock(&s->mu);
		if (!c->buf) return MHD_CONTENT_READER_END_WITH_ERROR;
	}
	if (c->off == c->n) return MHD_CONTENT_READER_END_OF_STREAM;
	k = c->n - c->off;
	if (k > max) k = max;
	memcpy(out, c->buf + c->off, k);
	c->off += k;
	return (ssize_t)k;
}

static void stream_free(void *cls)
{
	struct client *c = cls;
	pthread_mutex_lock(&c->s->mu);
	c->s->clients--;
	pthread_mutex_unlock(&c->s->mu);
	free(c->buf);
	free(c);
}

static enum MHD_Result answer(void *cls, struct MHD_Connection *con, const char *url, const char *method,
                              const char *version, const char *upload, size_t *nupload, void **ptr)
{
	msk_view_srv *s = cls;
	struct MHD_Response *r;
	enum MHD_Result ret;
	static int first;
	(void)version; (void)upload; (void)nupload;
	if (*ptr != &first) { *ptr = &first; return MHD_YES; }   /* headers first */
	*ptr = NULL;
	if (strcmp(method, "GET") && strcmp(method, "HEAD")) {
		r = MHD_create_response_from_buffer(0, (void *)"", MHD_RESPMEM_PERSISTENT);
		ret = MHD_queue_response(con, MHD_HTTP_METHOD_NOT_ALLOWED, r);
	} else if (!strcmp(url, "/") || !strcmp(url, "/index.html")) {
		r = MHD_create_response_from_buffer(s->npage, s->page, MHD_RESPMEM_PERSISTENT);
		MHD_add_response_header(r, "Content-Type", "text/html; charset=utf-8");
		ret = MHD_queue_response(con, MHD_HTTP_OK, r);
	} else if (!strcmp(url, "/state")) {
		const char *a = MHD_lookup_connection_value(con, MHD_GET_ARGUMENT_KIND, "after");
		struct client *c = calloc(1, sizeof *c);
		char *end = NULL;
		if (!c) return MHD_NO;
		c->s = s;
		c->seq = a ? strtol(a, &end, 10) : -1;
		if (!a || end == a || *end) c->seq = -1;
		pthread_mutex_lock(&s->mu);
		s->clients++;
		pthread_mutex_unlock(&s->mu);
		r = MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 64 * 1024, state_read, c, stream_free);
		MHD_add_response_header(r, "Content-Type", "application/json");
		MHD_add_response_header(r, "Cache-Control", "no-cache");
		ret = MHD_queue_response(con, MHD_HTTP_OK, r);
	} else if (!strcmp(url, "/stream")) {
		struct client *c = calloc(1, sizeof *c);
		if (!c) return MHD_NO;
		c->s = s;
		pthread_mutex_lock(&s->mu);
		s->clients++;
		/* the newest pose at once: a new client starts from the current state */
		c->seq = s->seq > 0 ? s->seq - 1 : 0;
		if (s->seq == 0) c->seq = 0;
		pthread_mutex_unlock(&s->mu);
		r = MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 64 * 1024, stream_read, c, stream_free);
		MHD_add_response_header(r, "Content-Type", "text/event-stream");
		MHD_add_response_header(r, "Cache-Control", "no-cache");
		ret = MHD_queue_response(con, MHD_HTTP_OK, r);
	} else {
		static const char nf[] = "not found\n";
		r = MHD_create_response_from_buffer(sizeof nf - 1, (void *)nf, MHD_RESPMEM_PERSISTENT);
		MHD_add_response_header(r, "Content-Type", "text/plain");
		ret = MHD_queue_response(con, MHD_HTTP_NOT_FOUND, r);
	}
	MHD_destroy_response(r);
	return ret;
}

int msk_view_srv_open(const char *addr, int port, const char *page, size_t npage,
                      msk_view_srv **out, msk_err *err)
{
	struct sockaddr_in sa;
	msk_view_srv *s;
	int fd, one = 1;
	*out = NULL;
	memset(&sa, 0, sizeof sa);
	sa.sin_family = AF_INET;
	sa.sin_port = htons((unsigned short)port);
	if (port < 1 || port > 65535 || inet_pton(AF_INET, addr, &sa.sin_addr) != 1)
		return msk_err_set(err, MSK_EINVAL, "", 0, 0, "'%s' port %d: an IPv4 address and a port in 1..65535 expected", addr, port);
	/* the port free?  (the daemon's own failure says nothing about why) */
	fd = socket(AF_INET, SOCK_STREAM, 0);
	if (fd >= 0) {
		setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
		if (bind(fd, (struct sockaddr *)&sa, sizeof sa)) {
			int e = errno;
			close(fd);
			return msk_err_set(err, MSK_EIO, "", 0, 0, "cannot listen on %s:%d: %s", addr, port,
			                   e == EADDRINUSE ? "the port is in use" : strerror(e));
		}
		close(fd);
	}
	if (!(s = calloc(1, sizeof *s)) || !(s->page = malloc(npage + 1))) {
		free(s);
		return msk_err_set(err, MSK_ENOMEM, "", 0, 0, "out of memory");
	}
	memcpy(s->page, page, npage);
	s->npage = npage;
	pthread_mutex_init(&s->mu, NULL);
	pthread_cond_init(&s->cv, NULL);
	s->d = MHD_start_daemon(MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_ERROR_LOG * 0,
	                        (uint16_t)port, NULL, NULL, answer, s,
	                        MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&sa,
	                        MHD_OPTION_CONNECTION_LIMIT, (unsigned)64,
	                        MHD_OPTION_END);
	if (!s->d) {
		free(s->page);
		free(s);
		return msk_err_set(err, MSK_EIO, "", 0, 0, "cannot listen on %s:%d (libmicrohttpd would not start)", addr, port);
	}
	*out = s;
	return 0;
}

int msk_view_srv_push(msk_view_srv *s, const char *data)
{
	size_t n = strlen(data);
	char *e = malloc(n + 9);
	if (!e) return MSK_ENOMEM;
	memcpy(e, "data: ", 6);
	memcpy(e + 6, data, n);
	memcpy(e + 6 + n, "\n\n", 3);
	pthread_mutex_lock(&s->mu);
	free(s->ev);
	s->ev = e;
	s->nev = n + 8;
	s->seq++;
	pthread_cond_broadcast(&s->cv);
	pthread_mutex_unlock(&s->mu);
	return 0;
}

void msk_view_srv_end(msk_view_srv *s)
{
	pthread_mutex_lock(&s->mu);
	s->ended = 1;
	pthread_cond_broadcast(&s->cv);
	pthread_mutex_unlock(&s->mu);
}

int msk_view_srv_clients(msk_view_srv *s)
{
	int n;
	pthread_mutex_lock(&s->mu);
	n = s->clients;
	pthread_mutex_unlock(&s->mu);
	return n;
}

long msk_view_srv_served(msk_view_srv *s)
{
	long n;
	pthread_mutex_lock(&s->mu);
	n = s->served;
	pthread_mutex_unlock(&s->mu);
	return n;
}

void msk_view_srv_free(msk_view_srv *s)
{
	if (!s) return;
	pthread_mutex_lock(&s->mu);
	s->closing = 1;
	pthread_cond_broadcast(&s->cv);
	pthread_mutex_unlock(&s->mu);
	MHD_stop_daemon(s->d);
	pthread_mutex_destroy(&s->mu);
	pthread_cond_destroy(&s->cv);
	free(s->ev);
	free(s->page);
	free(s);
}
