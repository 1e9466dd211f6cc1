// A small client of the Foxglove WebSocket protocol (subprotocol
// foxglove.websocket.v1, https://github.com/foxglove/ws-protocol), the part
// the live view needs: serverInfo, advertise, unadvertise and status from the
// server; subscribe, unsubscribe, and advertise + Client Message Data (a
// replay's controls, under the server's clientPublish capability) to it (with hx bridge's maxRateHz
// extension, docs/bridge.md); binary Message Data frames:
//   u8 opcode 0x01, u32 LE subscription id, u64 LE receive time (ns), payload.
// It reconnects after a lost connection; channels and subscriptions start
// afresh on every connection (the server forgets them too).

export const SUBPROTOCOL = "foxglove.websocket.v1";
const OP_MESSAGE_DATA = 0x01;
const OP_CLIENT_MESSAGE_DATA = 0x01; // client to server: the same opcode, a channel id instead

export class FoxgloveClient {
  /// url: ws://host:port/; handlers: onOpen(), onClose(), onServerInfo(info),
  /// onAdvertise(channel), onUnadvertise(channelId), onStatus(status),
  /// onMessage(subscriptionId, receiveTimeNs (BigInt), payload (DataView)),
  /// onProtocolError(text).
  constructor(url, handlers, { reconnectMs = 1000 } = {}) {
    this.url = url;
    this.handlers = handlers;
    this.reconnectMs = reconnectMs;
    this.channels = new Map(); // channel id -> advertised channel
    this.nextSubscriptionId = 1;
    this.socket = null;
    this.closedByUser = false;
    this.connect();
  }

  get connected() {
    return this.socket !== null && this.socket.readyState === WebSocket.OPEN;
  }

  connect() {
    const socket = new WebSocket(this.url, [SUBPROTOCOL]);
    socket.binaryType = "arraybuffer";
    this.socket = socket;
    socket.onopen = () => {
      this.channels.clear();
      this.handlers.onOpen?.();
    };
    socket.onclose = () => {
      this.channels.clear();
      this.handlers.onClose?.();
      if (!this.closedByUser) setTimeout(() => this.connect(), this.reconnectMs);
    };
    socket.onerror = () => {}; // onclose follows; the page shows "disconnected"
    socket.onmessage = (event) => {
      if (typeof event.data === "string") this.handleText(event.data);
      else this.handleBinary(event.data);
    };
  }

  close() {
    this.closedByUser = true;
    this.socket?.close();
  }

  handleText(text) {
    let message;
    try {
      message = JSON.parse(text);
    } catch (e) {
      this.handlers.onProtocolError?.(`not JSON from the server: ${text.slice(0, 80)}`);
      return;
    }
    switch (message.op) {
      case "serverInfo":
        this.handlers.onServerInfo?.(message);
        break;
      case "advertise":
        for (const channel of message.channels ?? []) {
          this.channels.set(channel.id, channel);
          this.handlers.onAdvertise?.(channel);
        }
        break;
      case "unadvertise":
        for (const id of message.channelIds ?? []) {
          this.channels.delete(id);
          this.handlers.onUnadvertise?.(id);
        }
        break;
      case "status":
        this.handlers.onStatus?.(message);
        break;
      default:
        break; // other ops (parameters, services, time) are not used here
    }
  }

  handleBinary(buffer) {
    const view = new DataView(buffer);
    if (view.byteLength < 1) return;
    const opcode = view.getUint8(0);
    if (opcode !== OP_MESSAGE_DATA) return; // time, service responses: not used
    if (view.byteLength < 13) {
      this.handlers.onProtocolError?.(`message data frame of ${view.byteLength} bytes (< 13)`);
      return;
    }
    const subscriptionId = view.getUint32(1, true);
    const receiveTimeNs = view.getBigUint64(5, true);
    const payload = new DataView(buffer, 13);
    this.handlers.onMessage?.(subscriptionId, receiveTimeNs, payload);
  }

  /// Subscribes to a channel; returns the subscription id. maxRateHz is hx
  /// bridge's downsampling extension (other servers ignore it).
  subscribe(channelId, { maxRateHz } = {}) {
    const id = this.nextSubscriptionId++;
    const subscription = { id, channelId };
    if (maxRateHz !== undefined) subscription.maxRateHz = maxRateHz;
    this.send({ op: "subscribe", subscriptions: [subscription] });
    return id;
  }

  unsubscribe(subscriptionId) {
    this.send({ op: "unsubscribe", subscriptionIds: [subscriptionId] });
  }

  /// Advertises a channel this client publishes on (the server must have
  /// the clientPublish capability): { id, topic, encoding, schemaName }.
  advertise(channel) {
    this.send({ op: "advertise", channels: [channel] });
  }

  /// One message on an advertised client channel: a Client Message Data
  /// frame, u8 opcode 0x01, u32 LE channel id, payload.
  publish(channelId, payload) {
    if (!this.connected) return false;
    const frame = new Uint8Array(5 + payload.byteLength);
    frame[0] = OP_CLIENT_MESSAGE_DATA;
    new DataView(frame.buffer).setUint32(1, channelId, true);
    frame.set(payload, 5);
    this.socket.send(frame);
    return true;
  }

  send(message) {
    if (this.connected) this.socket.send(JSON.stringify(message));
  }
}
