// The WebSocket to `bsn view`: reconnects after a drop, numbers the
// commands so each reply finds its caller, hands every other message to
// onMessage (protocol in docs/view.md).
export class Connection {
  constructor(url, { onMessage, onState }) {
    this.url = url;
    this.onMessage = onMessage;
    this.onState = onState;
    this.nextId = 1;
    this.pending = new Map();
    this.open();
  }

  open() {
    this.ws = new WebSocket(this.url);
    this.ws.onopen = () => this.onState(true);
    this.ws.onclose = () => {
      this.onState(false);
      for (const { reject } of this.pending.values()) reject(new Error('connection closed'));
      this.pending.clear();
      setTimeout(() => this.open(), 1000);
    };
    this.ws.onmessage = (event) => {
      const message = JSON.parse(event.data);
      if (message.type === 'reply' && this.pending.has(message.id)) {
        const { resolve } = this.pending.get(message.id);
        this.pending.delete(message.id);
        resolve(message);
        return;
      }
      this.onMessage(message);
    };
  }

  // Resolves with the server's reply ({ok, error?, ...}).
  send(command) {
    const id = String(this.nextId++);
    return new Promise((resolve, reject) => {
      if (this.ws.readyState !== WebSocket.OPEN) {
        reject(new Error('not connected'));
        return;
      }
      this.pending.set(id, { resolve, reject });
      this.ws.send(JSON.stringify({ ...command, id }));
    });
  }
}
