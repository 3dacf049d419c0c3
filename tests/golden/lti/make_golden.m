% Golden values for the LTI core (tests/golden/lti/lti_golden_test.cc reads the JSON).
%
% Run from the repository root:
%   octave-cli --no-gui tests/golden/lti/make_golden.m
% writes tests/golden/lti/lti_golden.json. Needs GNU Octave >= 7 (jsonencode) and the control
% package. The systems are seeded random stable systems up to 12 states and 4 inputs; their
% matrices are stored in the JSON, so the C++ test does not regenerate them.
%
% What Octave provides:
%   * c2d ZOH: Ad, Bd (same realisation as quadlab).
%   * c2d Tustin: Octave returns a different realisation (sqrt(T)-scaled B and C) of the same
%     transfer function, so only transfer-function invariants are stored: the Markov parameters
%     h0 = Dd, hk = Cd*Ad^(k-1)*Bd (k = 1..6) and the DC gain.
%   * step responses: step(sys, t) on a uniform grid, for input 1, all outputs.
%   * step metrics: control 3.4.0 has no stepinfo, so they are computed below from Octave's own
%     step response on a fine grid (100001 samples) with the definitions of SPEC.md:
%     crossings by linear interpolation (error <= dt^2*|y''|/(8|y'|) < 1e-6 s here), extrema by
%     the sign change of dy/dt = C(Ax + B) interpolated linearly.
1;  % script file: the functions below are defined before the main code uses them

function tc = reach(t, y, s, L)
  k = find(s * (y - L) >= 0, 1);
  if isempty(k), tc = NaN; elseif k == 1, tc = t(1);
  else tc = t(k-1) + (L - y(k-1)) / (y(k) - y(k-1)) * (t(k) - t(k-1)); end
end

function [te, ye] = extremum(t, y, yd, sg)
  % Refined maximum of sg*y (sg = +1: maximum, -1: minimum).
  N = numel(t);
  [~, k] = max(sg * y); te = t(k); ye = y(k);
  if k > 1 && k < N
    for i = [k-1, k]
      if sg * yd(i) > 0 && sg * yd(i+1) <= 0
        tau = yd(i) / (yd(i) - yd(i+1));
        te = t(i) + tau * (t(i+1) - t(i));
        % y at te by cubic Hermite interpolation (values and slopes at both ends)
        h = t(i+1) - t(i);
        h00 = 2*tau^3 - 3*tau^2 + 1; h10 = tau^3 - 2*tau^2 + tau;
        h01 = -2*tau^3 + 3*tau^2;    h11 = tau^3 - tau^2;
        ye = h00*y(i) + h10*h*yd(i) + h01*y(i+1) + h11*h*yd(i+1);
      end
    end
  end
end

function m = metrics(t, y, x, A, b, c, y0, yf)
  % SPEC.md step-metric definitions on samples; NaN where undefined.
  delta = yf - y0; s = sign(delta); N = numel(t);
  m.RiseTime = reach(t, y, s, y0 + 0.9 * delta) - reach(t, y, s, y0 + 0.1 * delta);
  m.DelayTime = reach(t, y, s, y0 + 0.5 * delta);
  m.RiseTime0to100 = reach(t, y, s, yf);
  band = 0.02 * abs(delta);
  k = find(abs(y - yf) > band, 1, "last");
  if isempty(k), m.SettlingTime = 0;
  elseif k == N, m.SettlingTime = NaN;
  else
    L = yf + sign(y(k) - yf) * band;
    m.SettlingTime = t(k) + (L - y(k)) / (y(k+1) - y(k)) * (t(k+1) - t(k));
  end
  yd = (c * (A * x' + b))';            % dy/dt at the samples (D u constant for t > 0)
  [~, yo] = extremum(t, y, yd, s);
  m.Overshoot = 100 * max(0, s * (yo - yf)) / abs(delta);
  [~, yu] = extremum(t, y, yd, -s);
  m.Undershoot = 100 * max(0, -s * (yu - y0)) / abs(delta);
  [~, kp] = max(abs(y - y0));
  if kp == N
    m.Peak = abs(delta); m.PeakTime = NaN;   % approached asymptotically
  else
    [tp, yp] = extremum(t, y, yd, sign(y(kp) - y0));
    m.Peak = abs(yp - y0); m.PeakTime = tp;
  end
  m.y_final = yf;
end

pkg load control;
rand("seed", 20261213);
randn("seed", 20261213);

sizes = [1 1 1; 2 1 1; 3 2 2; 4 1 1; 5 2 3; 6 3 2; 8 3 2; 10 4 3; 12 4 4; 12 2 1];
out = struct();
v = ver("control");
out.tool = sprintf("GNU Octave %s, control %s", version(), v.Version);
out.generated_by = "tests/golden/lti/make_golden.m";
cases = {};
for c = 1:rows(sizes)
  nx = sizes(c, 1); nu = sizes(c, 2); ny = sizes(c, 3);
  A = randn(nx);
  % Shift to make the slowest mode decay at a random rate in [0.3, 2] 1/s.
  A = A - (max(real(eig(A))) + 0.3 + 1.7 * rand()) * eye(nx);
  B = randn(nx, nu);
  C = randn(ny, nx);
  D = zeros(ny, nu);
  if mod(c, 3) == 0
    D = 0.1 * randn(ny, nu);   % some with feedthrough
  end
  sys = ss(A, B, C, D);
  Ts = 0.01 + 0.09 * rand();
  dz = c2d(sys, Ts, "zoh");
  dt = c2d(sys, Ts, "tustin");
  [Adt, Bdt, Cdt, Ddt] = ssdata(dt);
  markov = zeros(7, ny * nu);
  markov(1, :) = reshape(Ddt, 1, []);
  P = eye(nx);
  for k = 1:6
    markov(k + 1, :) = reshape(Cdt * P * Bdt, 1, []);
    P = P * Adt;
  end
  % Step response for input 1 on a coarse grid (compared sample by sample).
  tf_end = 10 / min(abs(real(eig(A))));
  tgrid = linspace(0, tf_end, 401)';
  [ys, ts] = step(sys(:, 1), tgrid);

  % Step metrics of channel (input 1 -> output 1) on a fine grid.
  s11 = sys(1, 1);
  tf_fine = 12 / min(abs(real(eig(A))));
  tfine = linspace(0, tf_fine, 100001)';
  [yf_, tf_, xf_] = step(s11, tfine);
  yfin = dcgain(s11);
  m = metrics(tf_, yf_, xf_, A, B(:, 1), C(1, :), 0, yfin);

  cs = struct();
  cs.nx = nx; cs.nu = nu; cs.ny = ny;
  cs.A = A; cs.B = B; cs.C = C; cs.D = D; cs.Ts = Ts;
  [cs.zoh_A, cs.zoh_B] = ssdata(dz);
  cs.tustin_markov = markov;       % rows k = 0..6, columns = vec(h_k) column-major (ny*nu)
  cs.tustin_dcgain = dcgain(dt);
  cs.tustin_poles_re = sort(real(eig(Adt)));
  cs.step_t = ts(:)';
  cs.step_y = reshape(ys, numel(ts), ny)';  % ny x N, input 1
  cs.metrics = m;
  cases{end + 1} = cs;
end
out.cases = cases;
fid = fopen("tests/golden/lti/lti_golden.json", "w");
fprintf(fid, "%s\n", jsonencode(out));
fclose(fid);
printf("wrote tests/golden/lti/lti_golden.json (%d cases)\n", numel(cases));

