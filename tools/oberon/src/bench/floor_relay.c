/* The C twin of `oberon bench-role floor-relay` (floor.rs): accepts the
 * echo, then the ping, on 127.0.0.1 port 0 and copies bytes each way on a
 * thread of its own, one blocking read and one write per message. Built
 * by `oberon bench latency --floor` with the system cc. */
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <unistd.h>

#define BUF (256 * 1024)

struct pair { int from, to; };

static void *copy(void *arg) {
    struct pair *p = arg;
    char *buf = malloc(BUF);
    if (!buf) return NULL;
    for (;;) {
        ssize_t n = read(p->from, buf, BUF);
        if (n <= 0) break;
        ssize_t off = 0;
        while (off < n) {
            ssize_t w = write(p->to, buf + off, (size_t)(n - off));
            if (w <= 0) goto done;
            off += w;
        }
    }
done:
    shutdown(p->to, SHUT_WR);
    free(buf);
    return NULL;
}

int main(void) {
    int l = socket(AF_INET, SOCK_STREAM, 0);
    struct sockaddr_in a = {0};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    if (l < 0 || bind(l, (struct sockaddr *)&a, sizeof a) || listen(l, 2) ||
        getsockname(l, (struct sockaddr *)&a, &len)) {
        perror("floor_relay: listen");
        return 1;
    }
    printf("relay listening on 127.0.0.1:%d\n", ntohs(a.sin_port));
    fflush(stdout);
    int echo = accept(l, NULL, NULL);
    int ping = accept(l, NULL, NULL);
    if (echo < 0 || ping < 0) {
        perror("floor_relay: accept");
        return 1;
    }
    int one = 1;
    setsockopt(echo, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    setsockopt(ping, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    struct pair there = {ping, echo}, back = {echo, ping};
    pthread_t t;
    if (pthread_create(&t, NULL, copy, &back)) {
        perror("floor_relay: thread");
        return 1;
    }
    copy(&there);
    pthread_join(t, NULL);
    return 0;
}
