/* A minimal robot for the mjxwalk link, version 2, written from docs/hardware.md alone.
 *
 * No physics: its joints hold a standing pose with a small sway; its feet alternate every 0.5 s.
 * It keeps the session rules (hello, peer, session id, seq, command age, its own watchdog,
 * goodbye) and counts what it got. Every sensor packet whose seq is a multiple of BAD (if BAD > 0)
 * carries a joint rate of 1e30 rad/s, which the controller must answer with no torque.
 *
 *   robot PORT SECONDS BAD     (PORT 0: any; the first line of stdout is "port N")
 *
 * At a goodbye, or after SECONDS, it prints one line of JSON with its counts and exits 0.
 * Loopback only (127.0.0.1). Little-endian hosts only (checked).
 */
#define _POSIX_C_SOURCE 200809L
#include <arpa/inet.h>
#include <errno.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#define SENSOR_SIZE 72
#define COMMAND_SIZE 52
#define FLAG_SAFE 1u
#define FLAG_FALLEN 2u
#define FLAG_HELLO 2u
#define FLAG_GOODBYE 4u
#define RING 256
#define WATCHDOG_S 0.05
#define MAX_AGE_S 0.02

static uint32_t crc32(const uint8_t *p, size_t n) { /* zlib's crc32: reflected, polynomial 0xEDB88320 */
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; i++) {
    c ^= p[i];
    for (int k = 0; k < 8; k++) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void put(uint8_t *b, size_t off, const void *v, size_t n) { memcpy(b + off, v, n); }
static uint32_t get_u32(const uint8_t *b, size_t off) {
  uint32_t v;
  memcpy(&v, b + off, 4);
  return v;
}

static int newer(uint32_t seq, uint32_t last) {
  uint32_t d = seq - last;
  return d != 0 && d < 0x80000000u;
}

int main(int argc, char **argv) {
  uint16_t one = 1;
  if (*(uint8_t *)&one != 1 || argc != 4) {
    fprintf(stderr, "usage: robot PORT SECONDS BAD (little-endian hosts only)\n");
    return 2;
  }
  int port = atoi(argv[1]);
  double seconds = atof(argv[2]);
  long bad = atol(argv[3]);
  int fd = socket(AF_INET, SOCK_DGRAM, 0);
  struct sockaddr_in me = {0}, peer = {0}, from;
  me.sin_family = AF_INET;
  me.sin_port = htons((uint16_t)port);
  me.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd < 0 || bind(fd, (struct sockaddr *)&me, sizeof me) != 0) {
    perror("robot: bind");
    return 1;
  }
  socklen_t len = sizeof me;
  getsockname(fd, (struct sockaddr *)&me, &len);
  printf("port %d\n", ntohs(me.sin_port));
  fflush(stdout);

  int in_session = 0, ended = 0;
  uint32_t session = 0, seq = 0, cmd_seq = 0;
  double ring_t[RING];
  uint32_t ring_seq[RING];
  uint8_t bad_seq[RING]; /* 1 where the sensor packet of that slot carried the fault */
  memset(ring_seq, 0, sizeof ring_seq);
  double last_cmd = -1e9, t0 = now_s(), next = t0;
  long ticks = 0, torque = 0, torque_on_bad = 0, safe = 0, hellos = 0, foreign = 0, old = 0, stale = 0;
  long sessions = 0, corrupt = 0, goodbye = 0;
  float tau_last[4] = {0, 0, 0, 0};

  while (!ended && now_s() - t0 < seconds) {
    double t = now_s();
    if (in_session && t >= next) { /* one sensor packet per 1 ms tick */
      uint8_t b[SENSOR_SIZE];
      memset(b, 0, sizeof b);
      seq++;
      double rt = t - t0;
      float q[4] = {0.1f, 0.3f, -0.1f, 0.3f}, dq[4];
      for (int j = 0; j < 4; j++) {
        q[j] += 0.01f * (float)sin(6.0 * rt + j);
        dq[j] = 0.06f * (float)cos(6.0 * rt + j);
      }
      int is_bad = bad > 0 && seq % (uint32_t)bad == 0;
      if (is_bad) dq[2] = 1e30f;
      uint8_t flags = (t - last_cmd > WATCHDOG_S) ? FLAG_SAFE : 0;
      uint8_t contact = ((long)(rt / 0.5) % 2) ? 2 : 1;
      memcpy(b, "MJXS", 4);
      b[4] = 2;
      b[5] = flags;
      put(b, 8, &session, 4);
      put(b, 12, &seq, 4);
      put(b, 16, &cmd_seq, 4);
      put(b, 24, &rt, 8);
      put(b, 32, q, 16);
      put(b, 48, dq, 16);
      b[64] = contact;
      uint32_t c = crc32(b, 68);
      put(b, 68, &c, 4);
      sendto(fd, b, sizeof b, 0, (struct sockaddr *)&peer, sizeof peer);
      ring_seq[seq % RING] = seq;
      ring_t[seq % RING] = t;
      bad_seq[seq % RING] = (uint8_t)is_bad;
      ticks++;
      next += 0.001;
      if (t - next > 0.1) next = t; /* far behind: re-phase */
    }
    double wait = in_session ? next - now_s() : 0.01;
    struct pollfd pfd = {fd, POLLIN, 0};
    if (poll(&pfd, 1, wait > 0 ? (int)(wait * 1000) : 0) <= 0) continue;
    uint8_t b[256];
    len = sizeof from;
    ssize_t n = recvfrom(fd, b, sizeof b, 0, (struct sockaddr *)&from, &len);
    if (n < 0) continue;
    double at = now_s();
    uint32_t crc;
    if (n != COMMAND_SIZE || (memcpy(&crc, b + 48, 4), crc != crc32(b, 48)) || memcmp(b, "MJXC", 4) || b[4] != 2 ||
        (b[5] & ~7u) || b[6] || b[7] || get_u32(b, 20)) {
      corrupt++;
      continue;
    }
    uint32_t c_session = get_u32(b, 8), c_seq = get_u32(b, 12), c_ack = get_u32(b, 16);
    float tau[4];
    memcpy(tau, b + 32, 16);
    int finite = 1;
    for (int j = 0; j < 4; j++) finite &= isfinite(tau[j]);
    if (!finite) {
      corrupt++;
      continue;
    }
    int from_peer = in_session && from.sin_addr.s_addr == peer.sin_addr.s_addr && from.sin_port == peer.sin_port;
    if (b[5] & FLAG_HELLO) {
      int idle = !in_session || at - last_cmd > WATCHDOG_S;
      if (!from_peer && !idle) {
        foreign++;
        continue;
      }
      if (!from_peer || c_session != session) { /* a new session: seq restarts */
        peer = from;
        session = c_session;
        seq = 0;
        in_session = 1;
        sessions++;
        memset(ring_seq, 0, sizeof ring_seq);
        next = now_s();
        cmd_seq = c_seq;
      } else if (newer(c_seq, cmd_seq)) {
        cmd_seq = c_seq;
      }
      hellos++;
      last_cmd = at;
      continue;
    }
    if (!from_peer) {
      foreign++;
      continue;
    }
    if (c_session != session || !newer(c_seq, cmd_seq)) {
      stale++;
      continue;
    }
    cmd_seq = c_seq;
    if (b[5] & FLAG_GOODBYE) {
      goodbye++;
      in_session = 0;
      ended = 1;
      break;
    }
    int fresh = c_ack != 0 && ring_seq[c_ack % RING] == c_ack && at - ring_t[c_ack % RING] <= MAX_AGE_S;
    if (!fresh && !(b[5] & FLAG_SAFE)) {
      old++; /* torques answering a sensor packet too old, or one never sent: not applied (a safe command is) */
      continue;
    }
    last_cmd = at;
    if (b[5] & FLAG_SAFE) {
      safe++;
      memset(tau_last, 0, sizeof tau_last);
    } else {
      torque++;
      torque_on_bad += bad_seq[c_ack % RING];
      memcpy(tau_last, tau, sizeof tau_last);
    }
  }
  printf("{\"ticks\": %ld, \"torque\": %ld, \"torque_on_bad\": %ld, \"safe\": %ld, \"hellos\": %ld, \"goodbye\": %ld, "
         "\"foreign\": %ld, \"old\": %ld, \"stale\": %ld, \"corrupt\": %ld, \"sessions\": %ld}\n",
         ticks, torque, torque_on_bad, safe, hellos, goodbye, foreign, old, stale, corrupt, sessions);
  close(fd);
  return 0;
}
