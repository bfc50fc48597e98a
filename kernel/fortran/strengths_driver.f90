!> Test driver of the Eq. (8) strengths and the stable-step helper of
!> module hfdem.
!>
!> Goal: a Fortran host gets bit for bit the facet strengths of
!> tests/reference/capi_strengths.tsv (made by tests/tests/capi_strengths.rs
!> from the Rust Weibull::facet_strengths, which hfdem run uses).
!> Setup: every row's facet alone, then all rows of one parameter set and
!> seed with consecutive facet numbers in one call; bad calls.
!> Expected: equal bit patterns; HFDEM_FAILED with the field named for a
!> NaN parameter and a zero area, nothing written; the stable step equals
!> 2 sqrt(m1 m2 / ((m1 + m2) K1)) for the paper's law.
!> Fortran has no unsigned integers: seed and first are passed as
!> integer(c_int64_t) (their bit patterns); rows with a facet number above
!> huge(0_c_int64_t) are skipped here.
!>
!> Usage: strengths_driver REFERENCE.tsv; prints 'N passed, N failed'.
program strengths_driver
  use, intrinsic :: iso_c_binding
  use, intrinsic :: ieee_arithmetic
  use hfdem
  implicit none
  integer, parameter :: MAXROW = 512
  real(c_double), parameter :: sets(HFDEM_N_WEIBULL, 0:1) = reshape([11.0d0, 440.0d0, 0.013d0, -11.0d0, &
                                                                      11.0d0, 440.0d0, 0.013d0, 11.0d0], &
                                                                     [HFDEM_N_WEIBULL, 2])
  integer :: set_of(MAXROW), nrows, passed, failed
  integer(c_int64_t) :: seed_of(MAXROW), first_of(MAXROW)
  real(c_double) :: area(MAXROW), want(MAXROW)
  character(len=4096) :: path

  passed = 0
  failed = 0
  if (command_argument_count() /= 1) then
    write (*, '(a)') 'usage: strengths_driver REFERENCE.tsv'
    error stop 2
  end if
  call get_command_argument(1, path)
  call read_reference(trim(path))
  call check_rows()
  call check_statuses()
  write (*, '(i0,a,i0,a)') passed, ' passed, ', failed, ' failed'
  if (failed > 0) error stop 1

contains

  subroutine expect(name, ok)
    character(len=*), intent(in) :: name
    logical, intent(in) :: ok
    if (ok) then
      passed = passed + 1
    else
      failed = failed + 1
      write (*, '(a,a)') 'FAIL ', name
    end if
  end subroutine

  subroutine read_reference(file)
    character(len=*), intent(in) :: file
    character(len=256) :: line
    character(len=20) :: first_text
    integer :: unit, ios, set
    integer(c_int64_t) :: seed, bits(2)
    open (newunit=unit, file=file, status='old', action='read', iostat=ios)
    if (ios /= 0) then
      write (*, '(a,a)') 'cannot open ', file
      error stop 2
    end if
    nrows = 0
    do
      read (unit, '(a)', iostat=ios) line
      if (ios /= 0) exit
      if (line(1:1) == '#' .or. len_trim(line) == 0) cycle
      read (line, '(i1,1x,i20,1x,a20,1x,z16,1x,z16)') set, seed, first_text, bits
      if (len_trim(adjustl(first_text)) >= 19) cycle
      if (nrows == MAXROW) exit
      nrows = nrows + 1
      set_of(nrows) = set
      seed_of(nrows) = seed
      read (first_text, *) first_of(nrows)
      area(nrows) = transfer(bits(1), 1.0_c_double)
      want(nrows) = transfer(bits(2), 1.0_c_double)
    end do
    close (unit)
    if (nrows == 0) error stop 2
  end subroutine

  subroutine check_rows()
    character(kind=c_char) :: msg(160)
    real(c_double) :: s(MAXROW)
    integer :: i, j, status
    logical :: ok
    ok = .true.
    do i = 1, nrows
      s(1) = -1.0d0
      status = hfdem_facet_strengths(sets(:, set_of(i)), HFDEM_N_WEIBULL, seed_of(i), first_of(i), area(i:i), &
                                     1_c_size_t, s, msg, int(size(msg), c_size_t))
      if (status /= HFDEM_OK .or. transfer(s(1), 1_c_int64_t) /= transfer(want(i), 1_c_int64_t)) ok = .false.
    end do
    call expect('each row alone', ok)
    ok = .true.
    i = 1
    do while (i <= nrows)
      j = i
      do while (j < nrows)
        if (set_of(j + 1) /= set_of(i) .or. seed_of(j + 1) /= seed_of(i) .or. first_of(j + 1) /= first_of(j) + 1) exit
        j = j + 1
      end do
      status = hfdem_facet_strengths(sets(:, set_of(i)), HFDEM_N_WEIBULL, seed_of(i), first_of(i), area(i:j), &
                                     int(j - i + 1, c_size_t), s, msg, int(size(msg), c_size_t))
      if (status /= HFDEM_OK .or. any(transfer(s(1:j - i + 1), [1_c_int64_t]) /= transfer(want(i:j), [1_c_int64_t]))) &
        ok = .false.
      i = j + 1
    end do
    call expect('consecutive rows at once', ok)
  end subroutine

  subroutine check_statuses()
    character(kind=c_char) :: msg(160)
    real(c_double) :: bad(HFDEM_N_WEIBULL), a(3), s(3), m1, m2, dt, expected
    real(c_double), parameter :: props(HFDEM_N_PROPS) = [4.6d7, 4.6d7, 440.0d0, 440.0d0, 0.04d0, 0.04d0, &
                                                         2.0d0, 0.0d0]
    type(hfdem_law_f64) :: law
    integer :: status
    bad = sets(:, 0)
    bad(2) = ieee_value(1.0_c_double, ieee_quiet_nan)
    a = [0.01d0, 0.0d0, 0.02d0]
    s = 7.0d0
    status = hfdem_facet_strengths(bad, HFDEM_N_WEIBULL, 1_c_int64_t, 0_c_int64_t, a, 1_c_size_t, s, msg, &
                                   int(size(msg), c_size_t))
    call expect('NaN sigma_0 named', status == HFDEM_FAILED .and. index(hfdem_message(msg), 'params[1]') > 0)
    status = hfdem_facet_strengths(sets(:, 0), HFDEM_N_WEIBULL, 1_c_int64_t, 0_c_int64_t, a, 3_c_size_t, s, msg, &
                                   int(size(msg), c_size_t))
    call expect('zero area named, nothing written', status == HFDEM_FAILED .and. &
                index(hfdem_message(msg), 'area[1]') > 0 .and. all(s == 7.0d0))
    status = hfdem_law_init_f64(law, props, HFDEM_N_PROPS, msg, int(size(msg), c_size_t))
    m1 = 2.0d-10
    m2 = 3.0d-10
    dt = hfdem_stable_step_f64(law, 0.5d0, m1, m2)
    expected = 2.0d0 * sqrt(m1 * m2 / ((m1 + m2) * 4.6d7))
    call expect('stable step', status == HFDEM_OK .and. abs(dt - expected) <= 1.0d-15 * expected)
    call expect('stable step of a bad mass is NaN', ieee_is_nan(hfdem_stable_step_f64(law, 0.0d0, -m1, m2)))
  end subroutine
end program
