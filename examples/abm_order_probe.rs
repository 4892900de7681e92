use naff::ode::{Abm, AbmOptions, OdeSystem};
struct Forced { lambda: f64, omega: f64 }
impl OdeSystem for Forced {
    fn dimension(&self) -> usize { 2 }
    fn derivatives(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = -self.lambda * y[0] + (self.omega * t).cos();
        dydt[1] = y[0] * (self.omega*t).sin() ;
    }
}
fn main() {
    let (l, w) = (0.1f64, 4.0f64);
    for t_end in [32.0] {
    for h in [0.125, 0.0625, 0.03125, 0.015625] {
        let mut abm = Abm::new(Forced{lambda:l, omega:w}, 0.0, &[0.0, 0.0], h, AbmOptions::default()).unwrap();
        let n = (t_end / h as f64).round() as u64;
        abm.step_n(n - abm.step_count());
        let t = abm.time();
        let y = abm.state();
        let c = -l / (l*l + w*w);
        let exact = c * (-l*t).exp() + (l*(w*t).cos() + w*(w*t).sin())/(l*l+w*w);
        println!("forced T={t_end} h={h} e0={:.3e} y1={:.16e}", y[0] - exact, y[1]);
    }}
}
