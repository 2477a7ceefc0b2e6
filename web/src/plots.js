// The time plots (uPlot): Euler angles of the selected node and the joint
// flexion angles of the body preset, over the last WINDOW_S seconds.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

const WINDOW_S = 10;

class SeriesPlot {
  constructor(container, names, colors) {
    this.names = names;
    this.data = [[], ...names.map(() => [])];
    this.plot = new uPlot(
      {
        width: container.clientWidth || 520,
        height: 170,
        scales: { x: { time: false } },
        axes: [{ label: 's' }, {}],
        series: [{}, ...names.map((label, i) => ({ label, stroke: colors[i], width: 1.5, spanGaps: false }))],
        legend: { live: false },
      },
      this.data,
      container,
    );
    this.dirty = false;
  }

  clear() {
    this.data = [[], ...this.names.map(() => [])];
    this.dirty = true;
  }

  push(t, values) {
    const last = this.data[0].length ? this.data[0][this.data[0].length - 1] : -Infinity;
    if (t < last - 1) this.clear();  // time went back: a replay seek
    this.data[0].push(t);
    values.forEach((v, i) => this.data[i + 1].push(v));
    const cut = this.data[0].findIndex((x) => x >= t - WINDOW_S);
    if (cut > 0) this.data = this.data.map((column) => column.slice(cut));
    this.dirty = true;
  }

  draw() {
    if (this.dirty) {
      this.plot.setData(this.data);
      this.dirty = false;
    }
  }
}

export class Plots {
  constructor(eulerContainer, jointContainer, jointNames) {
    this.euler = new SeriesPlot(eulerContainer, ['roll', 'pitch', 'yaw'], ['#d64545', '#2f855a', '#2b6cb0']);
    this.joints = new SeriesPlot(jointContainer, jointNames, ['#d64545', '#2b6cb0', '#805ad5', '#dd6b20', '#319795', '#b7791f']);
  }

  draw() {
    this.euler.draw();
    this.joints.draw();
  }
}
