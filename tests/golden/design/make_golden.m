% Golden values for quadlab's design module (tests/golden/design/design_golden.json).
%
% Regenerate (from the repository root):
%   octave-cli tests/golden/design/make_golden.m
% Produced with GNU Octave 7.3.0, control package 3.4.0 (lqr, dlqr, place call SLICOT SB02OD /
% SB01BD). The systems are seeded random draws (randn('state', seed)), stored in full in the JSON,
% so the C++ tests need neither Octave nor the seeds.
pkg load control
out = struct();
out.tool = sprintf('GNU Octave %s, control %s', version(), pkg('describe', 'control'){1}.version);
out.script = 'tests/golden/design/make_golden.m';

function M = rand_pd(k, shift)
  X = randn(k);
  M = X * X' + shift * eye(k);
  M = (M + M') / 2;
end

% ---- continuous LQR: (n, m, with cross term N?) ----
cases = [2 1 0; 3 1 0; 4 2 0; 5 2 1; 6 3 0; 8 2 1; 9 4 0; 10 3 0; 12 4 0; 12 4 1; 12 1 0];
lqr_cases = {};
for i = 1:rows(cases)
  n = cases(i, 1); m = cases(i, 2); use_n = cases(i, 3);
  seed = 1000 + i;
  randn('state', seed);
  A = randn(n); B = randn(n, m);
  Q = rand_pd(n, 0.1); R = rand_pd(m, 0.5);
  if use_n
    N = 0.1 * randn(n, m);
    [K, S, e] = lqr(A, B, Q, R, N);
  else
    N = zeros(n, m);
    [K, S, e] = lqr(A, B, Q, R);
  end
  lqr_cases{end + 1} = struct('seed', seed, 'A', A, 'B', B, 'Q', Q, 'R', R, 'N', N, ...
                              'K', K, 'S', S, 'poles_re', real(e(:))', 'poles_im', imag(e(:))');
end
out.lqr = lqr_cases;

% ---- discrete LQR ----
dcases = [2 1 0; 3 2 0; 4 1 1; 6 2 0; 8 3 1; 10 4 0; 12 4 0; 12 2 1];
dlqr_cases = {};
for i = 1:rows(dcases)
  n = dcases(i, 1); m = dcases(i, 2); use_n = dcases(i, 3);
  seed = 2000 + i;
  randn('state', seed);
  A = randn(n) / sqrt(n) * 1.1;   % spectral radius about 1.1: some unstable modes
  B = randn(n, m);
  Q = rand_pd(n, 0.1); R = rand_pd(m, 0.5);
  if use_n
    N = 0.1 * randn(n, m);
    [K, S, e] = dlqr(A, B, Q, R, N);
  else
    N = zeros(n, m);
    [K, S, e] = dlqr(A, B, Q, R);
  end
  dlqr_cases{end + 1} = struct('seed', seed, 'Ts', 0.1, 'A', A, 'B', B, 'Q', Q, 'R', R, 'N', N, ...
                               'K', K, 'S', S, 'poles_re', real(e(:))', 'poles_im', imag(e(:))');
end
out.dlqr = dlqr_cases;

% ---- pole placement: distinct poles, some complex pairs ----
pcases = [2 1; 3 1; 4 1; 6 1; 4 2; 6 2; 8 3; 10 4; 12 4; 12 2];
place_cases = {};
for i = 1:rows(pcases)
  n = pcases(i, 1); m = pcases(i, 2);
  seed = 3000 + i;
  randn('state', seed);
  A = randn(n); B = randn(n, m);
  npair = floor(n / 4);
  p = [];
  for k = 1:npair
    re = -(0.5 + 2 * k); im = 0.5 + k;
    p = [p; re + 1i * im; re - 1i * im];
  end
  nreal = n - numel(p);
  p = [p; -(1:nreal)' * 0.7 - 0.3];
  K = place(A, B, p);
  e = eig(A - B * K);
  place_cases{end + 1} = struct('seed', seed, 'A', A, 'B', B, ...
                                'poles', [real(p(:)) imag(p(:))], 'K', K, ...
                                'achieved_re', real(e(:))', 'achieved_im', imag(e(:))');
end
out.place = place_cases;

% ---- the rig (thesis 000): rank-1 B, two motors on one axis ----
A = [0 1; 0 0]; B = [0 0; 61.78827 -71.70997];
p = [-13.333333 + 9.095842i; -13.333333 - 9.095842i];
K = place(A, B, p);
out.rig_place = struct('A', A, 'B', B, 'poles', [real(p) imag(p)], 'K', K);

% ---- the 6-DOF attitude model (thesis 001, script in "Anexos"): not stabilizable ----
% Octave's lqr refuses it; lqr(A - eps*I) is stabilizable and its gain tends to the unique
% optimal gain linearly in eps. Richardson extrapolation of eps = 1e-3 and 1e-4 removes the
% first-order term (remaining error O(1e-7) relative).
g = 9.81; Ixx = 0.01683; Iyy = 0.01638; Izz = 0.02834; Jr = 5e-5; om = 250;
A = zeros(11); A(1,4) = -g; A(2,3) = g; A(3,6) = 1; A(4,7) = 1; A(5,8) = 1;
A(6,7) = -Jr*om/Ixx; A(7,6) = Jr*om/Iyy; A(9,3) = -1; A(10,4) = -1; A(11,5) = -1;
B = zeros(11,3); B(6,1) = 1/Ixx; B(7,2) = 1/Iyy; B(8,3) = 1/Izz;
Q = diag([1/(10/3.6)^2 1/(10/3.6)^2 1/(pi*10/180)^2 1/(pi*10/180)^2 1/(pi*360/180)^2 ...
          1/(pi)^2 1/(pi)^2 1/(pi)^2 1/(pi*10*0.1/180)^2 1/(pi*10*0.1/180)^2 1/(pi*360*0.1/180)^2]);
R = diag([1/(2^2) 1/(10^2) 1/(1^2)]);
K3 = lqr(A - 1e-3 * eye(11), B, Q, R);
K4 = lqr(A - 1e-4 * eye(11), B, Q, R);
out.attitude_limit = struct('A', A, 'B', B, 'Q', Q, 'R', R, 'K_eps_1e-3', K3, 'K_eps_1e-4', K4, ...
                            'K_extrapolated', (10 * K4 - K3) / 9);

txt = jsonencode(out);
fid = fopen(fullfile(fileparts(mfilename('fullpath')), 'design_golden.json'), 'w');
fputs(fid, txt); fputs(fid, "\n");
fclose(fid);
printf('wrote design_golden.json (%d lqr, %d dlqr, %d place cases)\n', numel(lqr_cases), ...
       numel(dlqr_cases), numel(place_cases));
