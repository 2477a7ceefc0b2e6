// The per-node table: one row per node from the 4 Hz stats message.
const COLUMNS = [
  (n) => n.label,
  (n) => n.addr,
  (n) => n.rate_hz.toFixed(1),
  (n) => n.loss_pct_1s.toFixed(2),
  (n) => n.loss_pct.toFixed(3),
  (n) => n.samples_received,
  (n) => n.samples_lost,
  (n) => (n.rssi_dbm === 0 ? '-' : n.rssi_dbm.toFixed(1)),
  (n) => (n.lqi === 0 ? '-' : n.lqi.toFixed(0)),
  (n) => (n.has_status ? n.battery_mv : '-'),
  (n) => n.calibration,
  (n) => (n.fit_error_pct === null ? '-' : n.fit_error_pct.toFixed(2)),
  (n) => (n.reference_ready ? 'yes' : '-'),
];

export class NodeTable {
  constructor(tbody) {
    this.tbody = tbody;
    this.rows = new Map();
  }

  update(nodes) {
    for (const node of nodes) {
      let row = this.rows.get(node.addr);
      if (!row) {
        row = this.tbody.insertRow();
        row.dataset.addr = node.addr;
        row.dataset.testid = 'node-row';
        COLUMNS.forEach(() => row.insertCell());
        this.rows.set(node.addr, row);
      }
      row.dataset.label = node.label;
      row.dataset.samplesReceived = node.samples_received;
      row.dataset.samplesLost = node.samples_lost;
      COLUMNS.forEach((column, i) => {
        const text = String(column(node));
        if (row.cells[i].textContent !== text) row.cells[i].textContent = text;
      });
    }
  }
}
