#ifdef __AVR__
#include "uart.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "config.h"
#include "lineio.h"

static RxRing rx;  // touched by the receive interrupt, and elsewhere only with interrupts off
static volatile uint8_t tx_buf[ARM3R_TX_SIZE];
static volatile uint8_t tx_head, tx_tail;
// Real-time commands: a stop is a flag (never lost, handled first); the others keep their order
// (a hold then a resume must not become a resume then a hold) in a small FIFO.
static volatile bool rt_stop;
static volatile bool rt_cancel;
static volatile uint8_t rx_before_cancel;  // bytes at the ring's tail received before the last cancel
static volatile uint8_t rt_fifo[8];
static volatile uint8_t rt_head, rt_count;
static volatile bool activity;
static RxFilter filter;

void uart_init() {
  filter.init();
  rx.init();
  tx_head = tx_tail = 0;
  // 115200 baud at 16 MHz with U2X: UBRR = 16 (2.1% error), as the Arduino core does.
  UCSR0A = _BV(U2X0);
  UBRR0H = 0;
  UBRR0L = (uint8_t)(F_CPU / 8 / ARM3R_BAUD - 1);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8N1
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

ISR(USART0_RX_vect) {
  uint8_t status = UCSR0A;
  uint8_t b = UDR0;
  activity = true;
  if (status & _BV(FE0)) b = RX_FRAMING_BYTE;
  uint8_t rt = filter.feed(b);
  if (rt != RT_NONE) {
    if (rt == RT_STOP) {
      rt_stop = true;
    } else if (rt == RT_CANCEL) {
      rt_cancel = true;
      rx_before_cancel = rx.count;  // everything in the ring now came before it
    } else if (rt_count < sizeof rt_fifo) {  // a flood of '?' beyond 8 unread is dropped
      rt_fifo[(uint8_t)(rt_head + rt_count) % sizeof rt_fifo] = rt;
      rt_count++;
    }
    return;
  }
  rx.receive(b, status & _BV(DOR0));  // DOR0: the hardware lost a byte before this one
}

ISR(USART0_UDRE_vect) {
  if (tx_head == tx_tail) {
    UCSR0B &= (uint8_t)~_BV(UDRIE0);
    return;
  }
  UDR0 = tx_buf[tx_tail];
  tx_tail = (uint8_t)((tx_tail + 1) % ARM3R_TX_SIZE);
}

int16_t uart_read(bool *before_cancel, bool *lost) {
  int16_t b;
  *before_cancel = false;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    b = rx.take(lost);
    if (b >= 0 && rx_before_cancel) {
      rx_before_cancel--;
      *before_cancel = true;
    }
  }
  return b;
}

uint8_t uart_rx_free() {
  uint8_t n;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { n = rx.free_bytes(); }
  return n;
}

void uart_write(uint8_t b) {
  uint8_t next = (uint8_t)((tx_head + 1) % ARM3R_TX_SIZE);
  while (next == tx_tail) {
    // Full: if interrupts are off (never in this firmware), send by polling.
    if (!(SREG & _BV(SREG_I)) && (UCSR0A & _BV(UDRE0))) {
      UDR0 = tx_buf[tx_tail];
      tx_tail = (uint8_t)((tx_tail + 1) % ARM3R_TX_SIZE);
    }
  }
  tx_buf[tx_head] = b;
  tx_head = next;
  UCSR0B |= _BV(UDRIE0);
}

uint8_t uart_take_realtime() {
  uint8_t rt = RT_NONE;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    if (rt_stop) {
      rt_stop = false;
      rt = RT_STOP;
    } else if (rt_cancel) {
      rt_cancel = false;
      rt = RT_CANCEL;
    } else if (rt_count) {
      rt = rt_fifo[rt_head];
      rt_head = (uint8_t)((rt_head + 1) % sizeof rt_fifo);
      rt_count--;
    }
  }
  return rt;
}

bool uart_take_activity() {
  bool a;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    a = activity;
    activity = false;
  }
  return a;
}
#endif
